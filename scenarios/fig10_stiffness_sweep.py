"""Fig. 10 and Table 2: bifurcation diagram and LLE over s 0..0.8 at dT = 50 K."""

import common


def main(argv=None):
    args = common.resolve(common.parser(__doc__, quick_num=161, full_num=401).parse_args(argv))
    fixed = common.base_params(args, dT=50.0)
    return common.sweep_scenario("fig10_stiffness_sweep", "s", 0.0, 0.8, fixed, args, common.PAPER_TABLE2,
                                 "time-varying stiffness coefficient s", "Fig. 10 / Table 2: dT = 50 K")


if __name__ == "__main__":
    raise SystemExit(common.run(main))
