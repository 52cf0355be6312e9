#!/usr/bin/env bash
# Hash the outputs of classify, sweep, map, basins, census and continue on the README's examples (at a
# reduced resolution), so that a refactoring can show they are unchanged: run it before and after and diff.
# The arrays of each .npz are hashed one by one and the metadata without fmu_sha256 and versions (an FMU
# rebuilt from changed sources has another sha256) and without the parameter `tangents` (SpurGearMesh 2.1.0
# added it: it records what the worker asked the FMU to integrate, not a physical parameter); CSV and JSON
# outputs are hashed as they are.
# Usage: bash docs/checks/engine_hashes.sh OUTDIR > hashes.txt
set -euo pipefail
out=${1:?give an output directory}
rm -rf "$out"; mkdir -p "$out"
gearfmu classify --set s=0.39 --set dT=50 --json > "$out/classify.json"
gearfmu classify --set s=0.75 --set dT=50 --json > "$out/classify2.json"
gearfmu sweep s 0 0.8 --num 64 --set dT=50 --starts 2 --jobs 2 --out "$out/sweep" > /dev/null
gearfmu sweep s 0 0.8 --num 40 --set dT=50 --follow --jobs 2 --out "$out/follow" > /dev/null
gearfmu map dT 20 200 --num 6 s 0 0.8 --num 5 --jobs 2 --out "$out/map" > /dev/null
gearfmu basins --set s=0.6 --set dT=50 --x -1.5 1.5 --v -1.5 1.5 --num 12 --jobs 2 --out "$out/basins" > /dev/null
gearfmu census s 0.3 0.8 --num 6 --set dT=50 --starts 6 --jobs 2 --out "$out/census" > /dev/null
gearfmu continue s 0.1 0.8 --set dT=50 --json --out "$out/continue" > "$out/continue.json"
python - "$out" <<'PY'
import hashlib, json, sys
from pathlib import Path
import numpy as np
root = Path(sys.argv[1])
for f in sorted(root.rglob("*")):
    if f.is_dir() or "chunks" in f.parts or f.suffix in (".png", ".pdf", ".svg") or f.name == "run.json":
        continue
    rel = f.relative_to(root)
    if f.suffix == ".npz":
        with np.load(f, allow_pickle=False) as z:
            for k in sorted(z.files):
                a = z[k]
                if k == "metadata":
                    m = json.loads(str(a))
                    for drop in ("fmu_sha256", "gearfmu", "fmpy"):
                        m.pop(drop, None)
                    if isinstance(m.get("parameters"), dict):
                        m["parameters"].pop("tangents", None)
                    data = json.dumps(m, sort_keys=True).encode()
                else:
                    data = a.dtype.str.encode() + str(a.shape).encode() + a.tobytes()
                print(hashlib.sha256(data).hexdigest()[:16], f"{rel}:{k}")
    else:
        print(hashlib.sha256(f.read_bytes()).hexdigest()[:16], rel)
PY
