#!/bin/bash
# The identification studies of docs/guide/identification.md, from the repository's root:
#   bash examples/identification_study.sh DIR
# 1. every shipped mismatched plant identified from its nominal file (held-out fit);
# 2. ILC with the identified nominal against the datasheet's (and the plant's own file);
# 3. identification from logs with Gaussian noise on q and q̇.
# Needs the release binary (cargo build --release) and python3 (standard library only).
set -euo pipefail
ROOT=$(cd "$(dirname "$0")/.." && pwd)
M=${MJ_ILC:-$ROOT/target/release/mj_ilc}
OUT=${1:?usage: identification_study.sh DIR}
mkdir -p "$OUT" && cd "$OUT"

held_out() { # identification.json -> one line
  python3 - "$1" "$2" <<'PY'
import json, sys
d = json.load(open(sys.argv[1] + '/identification.json'))
f = [x for x in d['fits'] if x['validation']][0]
print("%-22s r=%3d cond=%7.3g  held-out: identified %8.4f %% (worst joint %7.3f %%)  nominal %6.2f %%"
      % (sys.argv[2], len(d['base_parameters']), d['condition_number'],
         f['identified']['overall_percent'], max(f['identified']['percent']),
         f['nominal']['overall_percent']))
PY
}

excitations() { # name nominal frequency
  for s in 1 2; do
    "$M" excite --model "$ROOT/$2" --out "$1_ex$s.json" --seed $s --base-frequency "$3" > "$1_ex$s.txt" 2>&1
  done
}

identify_plant() { # name nominal plant
  local tag
  tag=$(basename "$3" .xml)
  for s in 1 2; do
    "$M" --config "$1_ex$s.json" --model "$ROOT/$3" --nominal "$ROOT/$2" \
      --log-dir "logs_${tag}_$s" --out "run_${tag}_$s" --no-plots > "run_${tag}_$s.txt" 2>&1
  done
  "$M" identify --model "$ROOT/$2" --log "logs_${tag}_1/trial_k1.csv" \
    --validate "logs_${tag}_2/trial_k1.csv" --out "id_$tag" > "id_$tag.txt" 2>&1
  held_out "id_$tag" "$tag"
}

echo "== 1. identification of the shipped plants, from the nominal file"
excitations two models/two_link.xml 0.2
for p in mass_plus20 mass_minus20 payload damping armature friction combined heavier distributed; do
  identify_plant two models/two_link.xml "models/plants/$p.xml"
done
excitations ur5e models/arms/ur5e.xml 0.1
for p in ur5e_payload ur5e_mass_plus10 ur5e_friction; do
  identify_plant ur5e models/arms/ur5e.xml "models/arms/$p.xml"
done
excitations panda models/arms/panda.xml 0.1
for p in panda_payload panda_mass_plus10 panda_friction; do
  identify_plant panda models/arms/panda.xml "models/arms/$p.xml"
done

echo "== 2. ILC with the identified nominal model"
ilc() { # label args...
  local label=$1
  shift
  "$M" "$@" --out "ilc_$label" --no-plots > "ilc_$label.txt" 2>&1
  python3 - "ilc_$label" "$label" <<'PY'
import json, sys
it = json.load(open(sys.argv[1] + '/summary.json'))['iterations']
print("%-18s RMS error k=1 %.3e  k=5 %.3e  k=%d %.3e rad  max|dhat| at k=%d %.4g N·m"
      % (sys.argv[2], it[0]['rms_error'], it[4]['rms_error'], len(it), it[-1]['rms_error'],
         len(it), max(it[-1]['max_abs_dhat'])))
PY
}
ilc two_datasheet --model "$ROOT/models/plants/heavier.xml" --nominal "$ROOT/models/two_link.xml"
ilc two_identified --model "$ROOT/models/plants/heavier.xml" --nominal id_heavier/identified.xml
ilc two_plant_file --model "$ROOT/models/plants/heavier.xml" --nominal "$ROOT/models/plants/heavier.xml"
for arm in ur5e panda; do
  ilc ${arm}_datasheet --config "$ROOT/models/scenarios/$arm.json" \
    --model "$ROOT/models/arms/${arm}_payload.xml" --nominal "$ROOT/models/arms/$arm.xml"
  ilc ${arm}_identified --config "$ROOT/models/scenarios/$arm.json" \
    --model "$ROOT/models/arms/${arm}_payload.xml" --nominal "id_${arm}_payload/identified.xml"
  ilc ${arm}_plant_file --config "$ROOT/models/scenarios/$arm.json" \
    --model "$ROOT/models/arms/${arm}_payload.xml" --nominal "$ROOT/models/arms/${arm}_payload.xml"
done

echo "== 3. identification from noisy logs (Gaussian noise on q and q̇, seeded)"
for case in "heavier models/two_link.xml 2" "ur5e_payload models/arms/ur5e.xml 6"; do
  set -- $case
  for std in 1e-4 1e-3; do
    python3 - "logs_$1_1/trial_k1.csv" "noisy_$1_$std.csv" "$std" "$3" <<'PY'
import random, sys
src, dst, std, n = sys.argv[1], sys.argv[2], float(sys.argv[3]), int(sys.argv[4])
random.seed(7)
out = []
for line in open(src):
    if line.startswith('#') or line.startswith('t'):
        out.append(line.rstrip('\n'))
        continue
    v = [float(x) for x in line.split(',')]
    for i in range(1, 1 + 2 * n):
        v[i] += random.gauss(0.0, std)
    out.append(','.join(repr(x) for x in v))
open(dst, 'w').write('\n'.join(out) + '\n')
PY
    "$M" identify --model "$ROOT/$2" --log "noisy_$1_$std.csv" \
      --validate "logs_$1_2/trial_k1.csv" --out "idn_$1_$std" > "idn_$1_$std.txt" 2>&1
    held_out "idn_$1_$std" "$1 noise $std"
  done
done
