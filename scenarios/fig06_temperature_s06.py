"""Fig. 6 and Table 1: bifurcation diagram and LLE over dT 20..200 K at s = 0.6."""

import common


def main(argv=None):
    args = common.resolve(common.parser(__doc__, quick_num=121, full_num=361).parse_args(argv))
    fixed = common.base_params(args, s=0.6)
    return common.sweep_scenario("fig06_temperature_s06", "dT", 20.0, 200.0, fixed, args, common.PAPER_TABLE1,
                                 "temperature rise dT (K)", "Fig. 6 / Table 1: s = 0.6")


if __name__ == "__main__":
    raise SystemExit(common.run(main))
