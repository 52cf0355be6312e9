"""Fig. 17 and Table 3: bifurcation diagram and LLE over the damping ratio xi at dT = 50 K.

The paper does not state s for this sweep; --s chooses it (default 0.6, the value of its
Fig. 6; s = 0.1 is the other value the paper uses).
"""

import common


def main(argv=None):
    p = common.parser(__doc__, quick_num=100, full_num=300)
    p.add_argument("--s", type=float, default=0.6, help="stiffness coefficient of the sweep (default 0.6)")
    args = common.resolve(p.parse_args(argv))
    fixed = common.base_params(args, dT=50.0, s=args.s)
    return common.sweep_scenario("fig17_damping_sweep", "xi", 0.005, 0.2, fixed, args, common.PAPER_TABLE3,
                                 "mesh damping ratio xi", f"Fig. 17 / Table 3: dT = 50 K, s = {args.s:g}")


if __name__ == "__main__":
    raise SystemExit(common.run(main))
