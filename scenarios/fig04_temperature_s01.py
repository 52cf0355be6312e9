"""Fig. 4: bifurcation diagram and LLE over the temperature rise dT 20..200 K at s = 0.1."""

import common


def main(argv=None):
    args = common.resolve(common.parser(__doc__, quick_num=61, full_num=201).parse_args(argv))
    fixed = common.base_params(args, s=0.1)
    return common.sweep_scenario("fig04_temperature_s01", "dT", 20.0, 200.0, fixed, args, common.PAPER_FIG4,
                                 "temperature rise dT (K)", "Fig. 4: s = 0.1")


if __name__ == "__main__":
    raise SystemExit(common.run(main))
