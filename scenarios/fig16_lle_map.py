"""Fig. 16: largest Lyapunov exponent over (dT 20..200 K, s 0..0.8)."""

import common


def main(argv=None):
    p = common.parser(__doc__)
    p.add_argument("--nx", type=int, default=None, help="dT grid (default 46; quick 31)")
    p.add_argument("--ny", type=int, default=None, help="s grid (default 41; quick 27)")
    args = common.resolve(p.parse_args(argv))
    nx = args.nx or (31 if args.quick else 46)
    ny = args.ny or (27 if args.quick else 41)
    return common.map_scenario("fig16_lle_map", args, common.base_params(args), nx, ny)


if __name__ == "__main__":
    raise SystemExit(common.run(main))
