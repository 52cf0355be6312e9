"""Figs 18-20: dynamic characteristics at dT = 50 K for xi = 0.01, 0.08, 0.18 (paper: chaotic, period 2, 1).

As for Fig. 17, --s chooses the unstated stiffness coefficient (default 0.6).
"""

import common

CASES = [(0.01, "chaotic"), (0.08, "period-2"), (0.18, "period-1")]


def main(argv=None):
    p = common.parser(__doc__)
    p.add_argument("--s", type=float, default=0.6, help="stiffness coefficient (default 0.6)")
    args = common.resolve(p.parse_args(argv))
    cases = [(f"xi{xi:g}_dT50", common.base_params(args, xi=xi, dT=50.0, s=args.s), claim) for xi, claim in CASES]
    return common.panel_scenario("fig18_20", cases, args)


if __name__ == "__main__":
    raise SystemExit(common.run(main))
