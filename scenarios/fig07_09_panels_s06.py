"""Figs 7-9: dynamic characteristics at s = 0.6 for dT = 20, 42, 120 K (paper: period 2, 4, 2)."""

import common

CASES = [(20.0, "period-2"), (42.0, "period-4"), (120.0, "period-2")]


def main(argv=None):
    args = common.resolve(common.parser(__doc__).parse_args(argv))
    cases = [(f"s0.6_dT{dT:g}", common.base_params(args, s=0.6, dT=dT), claim) for dT, claim in CASES]
    return common.panel_scenario("fig07_09", cases, args)


if __name__ == "__main__":
    raise SystemExit(common.run(main))
