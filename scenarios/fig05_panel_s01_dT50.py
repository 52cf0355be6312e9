"""Fig. 5: dynamic characteristics at s = 0.1, dT = 50 K (paper: period-1)."""

import common


def main(argv=None):
    args = common.resolve(common.parser(__doc__).parse_args(argv))
    return common.panel_scenario("fig05", [("s0.1_dT50", common.base_params(args, s=0.1, dT=50.0), "period-1")],
                                 args)


if __name__ == "__main__":
    raise SystemExit(common.run(main))
