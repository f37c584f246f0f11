#!/usr/bin/env bash
# `grasp plan` from a cold start against Qhull's qconvex on the same cloud,
# side by side (issue 14, docs/performance.md "Cold and warm").
#
#   scripts/cold_vs_qconvex.sh [CLOUD.ply] [RUNS] [GRASP]
#
# CLOUD defaults to the bundled tilted noisy hex nut (2,704 points, the
# thesis's size), RUNS to 21, GRASP to build/release/apps/grasp/grasp. Each run
# starts one `grasp plan` process and one `qconvex C-0.002 Ts` process, in
# alternation, so that both meet the same load. Printed per program: the
# median and the lowest of
#   grasp:    timing_s.hull + timing_s.plan (what `grasp plan` itself reports:
#             the height filter, the merged hull and the planner, steady_clock,
#             on its one call; reading the file is not in it);
#   qconvex:  its "CPU seconds to compute hull (after input)" (its merged hull,
#             C-0.002: a 2 mm centrum merge, no planner).
# The machine's load average is printed before and after: on a shared machine
# compare the two columns of one run, never runs of different days.
# Needs qconvex (Debian: qhull-bin) and python3 (to write the cloud as
# Qhull's text input and to read the JSON).
set -euo pipefail
cd "$(dirname "$0")/.."
cloud=${1:-data/clouds/hex_nut_tilted_noisy.ply}
runs=${2:-21}
grasp=${3:-build/release/apps/grasp/grasp}

command -v qconvex > /dev/null || { echo "cold_vs_qconvex.sh: qconvex not found (Debian: apt-get install qhull-bin)" >&2; exit 2; }
command -v python3 > /dev/null || { echo "cold_vs_qconvex.sh: python3 not found" >&2; exit 2; }
[[ -x "$grasp" ]] || { echo "cold_vs_qconvex.sh: $grasp is not an executable (build first: scripts/setup.sh build/release)" >&2; exit 2; }
[[ -f "$cloud" ]] || { echo "cold_vs_qconvex.sh: $cloud: no such file" >&2; exit 2; }
[[ "$runs" =~ ^[1-9][0-9]*$ ]] || { echo "cold_vs_qconvex.sh: RUNS = '$runs': expected a positive integer" >&2; exit 2; }

work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
# The same points as Qhull text ("3", the count, one point per line), with 9 significant digits
# (a float32 PLY's values exactly).
python3 - "$cloud" "$work/cloud.txt" << 'EOF'
import struct, sys
data = open(sys.argv[1], 'rb').read()
end = data.index(b'end_header') + len(b'end_header')
end = data.index(b'\n', end) + 1
header = data[:end].decode('ascii').splitlines()
fmt = next(l.split()[1] for l in header if l.startswith('format'))
n = next(int(l.split()[2]) for l in header if l.startswith('element vertex'))
props = []
for l in header[header.index(next(l for l in header if l.startswith('element vertex'))) + 1:]:
    if not l.startswith('property'):
        break
    props.append((l.split()[1], l.split()[2]))
names = [p[1] for p in props]
xyz = [names.index(a) for a in ('x', 'y', 'z')]
rows = []
if fmt == 'ascii':
    for line in data[end:].decode('ascii').split('\n')[:n]:
        v = line.split()
        rows.append([v[i] for i in xyz])
else:
    codes = {'float': 'f', 'float32': 'f', 'double': 'd', 'float64': 'd', 'uchar': 'B', 'uint8': 'B', 'char': 'b',
             'int8': 'b', 'short': 'h', 'int16': 'h', 'ushort': 'H', 'uint16': 'H', 'int': 'i', 'int32': 'i',
             'uint': 'I', 'uint32': 'I'}
    record = ('<' if fmt == 'binary_little_endian' else '>') + ''.join(codes[p[0]] for p in props)
    size = struct.calcsize(record)
    for k in range(n):
        v = struct.unpack_from(record, data, end + k * size)
        rows.append(['%.9g' % v[i] for i in xyz])
with open(sys.argv[2], 'w') as out:
    out.write('3\n%d\n' % n)
    out.writelines(' '.join(r) + '\n' for r in rows)
EOF

echo "cloud: $cloud ($(sed -n 2p "$work/cloud.txt") points), $runs runs each, alternating"
echo "machine: $(nproc) CPUs, $(lscpu | sed -n 's/^Model name: *//p'), load before: $(cut -d' ' -f1-3 /proc/loadavg)"
: > "$work/grasp.ms"
: > "$work/qconvex.ms"
for ((i = 0; i < runs; ++i)); do
  "$grasp" plan "$cloud" --output "$work/plan.json"
  python3 -c "import json,sys; t=json.load(open(sys.argv[1]))['timing_s']; print((t['hull']+t['plan'])*1e3)" \
    "$work/plan.json" >> "$work/grasp.ms"
  qconvex C-0.002 Ts < "$work/cloud.txt" 2>&1 |
    sed -n 's/.*CPU seconds to compute hull (after input): *\([0-9.e+-]*\).*/\1/p' |
    python3 -c "import sys; print(float(sys.stdin.read())*1e3)" >> "$work/qconvex.ms"
done
echo "load after: $(cut -d' ' -f1-3 /proc/loadavg)"
python3 - "$work/grasp.ms" "$work/qconvex.ms" << 'EOF'
import statistics, sys
g = [float(x) for x in open(sys.argv[1])]
q = [float(x) for x in open(sys.argv[2])]
print('grasp plan, hull + plan (cold): median %.3f ms, lowest %.3f ms' % (statistics.median(g), min(g)))
print('qconvex C-0.002, after input:   median %.3f ms, lowest %.3f ms' % (statistics.median(q), min(q)))
print('ratio of the medians: %.2f' % (statistics.median(g) / statistics.median(q)))
EOF
