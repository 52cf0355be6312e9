"""Figs 11-15: dynamic characteristics at dT = 50 K for s = 0.2, 0.39, 0.45, 0.56, 0.75.

The paper reports period 1, 3, 2, 2 and chaotic motion.
"""

import common

CASES = [(0.2, "period-1"), (0.39, "period-3"), (0.45, "period-2"), (0.56, "period-2"), (0.75, "chaotic")]


def main(argv=None):
    args = common.resolve(common.parser(__doc__).parse_args(argv))
    cases = [(f"s{s:g}_dT50", common.base_params(args, s=s, dT=50.0), claim) for s, claim in CASES]
    return common.panel_scenario("fig11_15", cases, args)


if __name__ == "__main__":
    raise SystemExit(common.run(main))
