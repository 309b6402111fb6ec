# options.threads: validated, lowered to --threads-per-solve, and the answer
# the same to the byte whatever the count (diagnostics.threads aside).

section "options.threads"
# A system of 20,000 loads and one of 300 (past the 256 where a solve
# shares its sweeps: three chunks of 128): the one-fixed fixture's load,
# repeated at poles and joints that vary.
python3 - "$FIXTURES/one-fixed.request.json" "$OUT/big" << 'EOF'
import json, sys
d = json.load(open(sys.argv[1]))
base = d["loads"][0]
base["joint"].pop("friction", None)
p = base["joint"]["pole"]["carrier"]
types = ["fixed", "spherical", "revolute", "prismatic"]
loads = []
for i in range(20000):
    j = dict(base["joint"], type=types[i % 4])
    if i % 4 >= 2:
        j["axis"] = [1, 0.1 * (i % 7), 0.01 * (i % 11)]
    j["pole"] = {"load": base["joint"]["pole"]["load"],
                 "carrier": [p[0] + 0.001 * (i % 97), p[1] - 0.002 * (i % 89), p[2] + 0.0005 * (i % 83)]}
    loads.append(dict(base, name="load-%d" % i, joint=j))
d["loads"] = loads
d.pop("options", None)
text = json.dumps(d)
open(sys.argv[2] + ".json", "w").write(text)
for name, t in (("1", "1"), ("2", "2"), ("auto", '"auto"')):
    open(sys.argv[2] + "-" + name + ".json", "w").write(text[:-1] + ', "options": {"threads": %s}}' % t)
d["loads"] = loads[:300]
text = json.dumps(d)
for name, t in (("1", "1"), ("2", "2")):
    open(sys.argv[2] + "-300-" + name + ".json", "w").write(text[:-1] + ', "options": {"threads": %s}}' % t)
small = json.load(open(sys.argv[1]))
bad = {"zero": 0, "many": 65, "half": 1.5, "word": "all", "negative": -2}
for name, t in bad.items():
    small.setdefault("options", {})["threads"] = t
    json.dump(small, open(sys.argv[2] + "-bad-" + name + ".json", "w"))
EOF

# without_threads FILE: the body with diagnostics.threads taken out, as text
without_threads() { sed 's/,"threads":[0-9]*}/}/' "$1"; }
# threads_are FILE N: diagnostics.threads is N (the last member of diagnostics;
# grep, not json_get.py: these bodies are megabytes)
threads_are() {
    local got
    got=$(grep -o '"diagnostics":{[^}]*"threads":[0-9]*}' "$1" | sed 's/.*"threads":\([0-9]*\)}/\1/')
    [ "$got" = "$2" ] || { echo "       diagnostics.threads: '$got', want '$2'"; return 1; }
}

start_daemon threads-default || return 0
post /v1/solve "$OUT/big-2.json"
check "threads 2 under the default --threads-per-solve: 200" status_is 200
check "... solved on 1 thread (the default limit)" threads_are "$OUT/body" 1
for name in zero many half word negative; do
    post /v1/solve "$OUT/big-bad-$name.json"
    check "threads $name: 422 invalid_request" jis "$OUT/body" /error/code invalid_request
    check "... at /options/threads" jis "$OUT/body" /error/pointer /options/threads
done
stop_daemon

start_daemon threads-two --threads-per-solve 2 || return 0
post /v1/solve "$OUT/big.json"
check "no options.threads: 1 thread" threads_are "$OUT/body" 1
without_threads "$OUT/body" > "$OUT/ans-none"
post /v1/solve "$OUT/big-1.json"
without_threads "$OUT/body" > "$OUT/ans-1"
post /v1/solve "$OUT/big-2.json"
check "threads 2 under --threads-per-solve 2: 200" status_is 200
check "... solved on 2 threads" threads_are "$OUT/body" 2
without_threads "$OUT/body" > "$OUT/ans-2"
check "... the answer byte-identical to 1 thread's" cmp -s "$OUT/ans-1" "$OUT/ans-2"
check "... and to the answer without the option" cmp -s "$OUT/ans-none" "$OUT/ans-2"
post /v1/solve "$OUT/big-auto.json"
cpus=$(nproc)
want=$((cpus < 2 ? cpus : 2))
check "threads auto: the CPUs, at most the limit ($want)" threads_are "$OUT/body" "$want"
post /v1/solve "$OUT/big-300-1.json"
without_threads "$OUT/body" > "$OUT/ans-300-1"
post /v1/solve "$OUT/big-300-2.json"
check "300 loads, threads 2: solved on 2 threads" threads_are "$OUT/body" 2
without_threads "$OUT/body" > "$OUT/ans-300-2"
check "... the answer byte-identical to 1 thread's" cmp -s "$OUT/ans-300-1" "$OUT/ans-300-2"
post /v1/solve "$FIXTURES/one-fixed.request.json"
check "a small system stays on 1 thread" threads_are "$OUT/body" 1
stop_daemon
check "SIGTERM: gaussrxd exits 0" test "$DSTATUS" = 0

"$GAUSSRX" solve "$OUT/big-2.json" > "$OUT/cli-2.json"
check "gaussrx solve: threads 2 runs on 2" threads_are "$OUT/cli-2.json" 2
{ without_threads "$OUT/cli-2.json"; } | tr -d '\n' > "$OUT/cli-ans-2"
tr -d '\n' < "$OUT/ans-2" > "$OUT/ans-2-flat"
check "... the same answer as gaussrxd's" cmp -s "$OUT/cli-ans-2" "$OUT/ans-2-flat"
