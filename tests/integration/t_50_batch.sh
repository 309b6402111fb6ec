# POST /v1/solve/batch: order, per-item errors, whole-document errors, queue full.

section "batch"
start_daemon batch --solver-threads 2 || return 0

# A batch of every fixture with a broken case in the middle; each item must be
# the single solve of its case plus "index".
python3 - "$FIXTURES" "$OUT" <<'PY'
import glob, json, os, sys
fixtures, out = sys.argv[1], sys.argv[2]
files = sorted(glob.glob(os.path.join(fixtures, "*.request.json")))
cases = [json.load(open(f)) for f in files]
bad = json.loads(json.dumps(cases[0]))
bad["loads"][0]["mass"] = 0
middle = len(cases) // 2
cases.insert(middle, bad)
json.dump({"cases": cases}, open(os.path.join(out, "batch.json"), "w"))
open(os.path.join(out, "batch-middle"), "w").write(str(middle))
for i, c in enumerate(cases):
    json.dump(c, open(os.path.join(out, "case-%d.json" % i), "w"))
open(os.path.join(out, "batch-count"), "w").write(str(len(cases)))
PY
count=$(cat "$OUT/batch-count"); middle=$(cat "$OUT/batch-middle")
for i in $(seq 0 $((count - 1))); do
    post /v1/solve "$OUT/case-$i.json"
    cp "$OUT/body" "$OUT/single-$i.json"
done
post /v1/solve/batch "$OUT/batch.json"
check "a batch with a bad case is 200" status_is 200
cp "$OUT/body" "$OUT/batch-result.json"
check "... with $count results" jis "$OUT/batch-result.json" /results/$((count - 1))/index $((count - 1))
check "... and no more" jis "$OUT/batch-result.json" /results/$count "<missing>"
items_match() {
    python3 - "$OUT" "$count" <<'PY'
import json, os, sys
out, n = sys.argv[1], int(sys.argv[2])
results = json.load(open(os.path.join(out, "batch-result.json")))["results"]
ok = True
for i, item in enumerate(results):
    single = json.load(open(os.path.join(out, "single-%d.json" % i)))
    if item.pop("index", None) != i or item != single:
        print("       item %d differs from the single solve of case %d" % (i, i))
        ok = False
sys.exit(0 if ok and len(results) == n else 1)
PY
}
check "... each item is its case's single solve, with its index, in order" items_match
check "... the bad case is an error item" jis "$OUT/batch-result.json" /results/$middle/status error
check "... invalid_physics" jis "$OUT/batch-result.json" /results/$middle/error/code invalid_physics
check "... its pointer relative to its case" jis "$OUT/batch-result.json" /results/$middle/error/pointer /loads/0/mass
check "... the case after it is solved" jis "$OUT/batch-result.json" /results/$((middle + 1))/status ok

printf '{"cases": [{"carrier": ' > "$OUT/batch-malformed.json"
post /v1/solve/batch "$OUT/batch-malformed.json"
check "a malformed batch document is 400 as a whole" status_is 400
check "... malformed_json" jis "$OUT/body" /error/code malformed_json
check "... with a line" jis "$OUT/body" /error/line 1
printf '{"cases": []}' > "$OUT/batch-empty.json"
post /v1/solve/batch "$OUT/batch-empty.json"
check "an empty batch is 200" status_is 200
check '... {"results":[]}' test "$(cat "$OUT/body")" = '{"results":[]}'
stop_daemon
check "SIGTERM: gaussrxd exits 0" test "$DSTATUS" = 0

section "batch on one solver thread: one reused scratch solution"
# Cases that shrink and grow (5, 3 with a release, 4 with two, 1, 5 loads) all
# solved in turn on the one thread's gx_solution: each item must still be what
# a fresh process (gaussrx solve) prints for its case.
start_daemon reuse --solver-threads 1 || return 0
REUSE="five-mixed friction-release release-two-of-four one-fixed five-mixed"
python3 - "$FIXTURES" "$OUT" $REUSE <<'PY'
import json, os, sys
fixtures, out, names = sys.argv[1], sys.argv[2], sys.argv[3:]
cases = [json.load(open(os.path.join(fixtures, n + ".request.json"))) for n in names]
json.dump({"cases": cases}, open(os.path.join(out, "reuse.json"), "w"))
PY
i=0
for name in $REUSE; do
    "$GAUSSRX" solve "$FIXTURES/$name.request.json" > "$OUT/single-$i.json"
    i=$((i + 1))
done
post /v1/solve/batch "$OUT/reuse.json"
check "the batch is 200" status_is 200
cp "$OUT/body" "$OUT/batch-result.json"
count=$i
check "... each item equals gaussrx solve of its case" items_match
stop_daemon
check "SIGTERM: gaussrxd exits 0" test "$DSTATUS" = 0

section "batch queue full: --solver-threads 1 --batch-queue 1"
start_daemon queue --solver-threads 1 --batch-queue 1 --max-body 96M || return 0
# A heavy batch: 32 cases of 2000 loads (64 MB), a second or more on one thread
# (seconds under valgrind). It stays queued until its last chunk is taken (3/4
# of its time); a small batch sent while it is queued finds the queue full. Its
# size, not a sleep, makes the window: the solver got 3x faster and 16 cases
# were not always seen queued under valgrind.
python3 - "$FIXTURES/five-mixed.request.json" "$OUT" <<'PY'
import copy, json, os, sys
d = json.load(open(sys.argv[1]))
base = d["loads"]
d["loads"] = []
for i in range(2000):
    load = copy.deepcopy(base[i % len(base)])
    load["name"] = "L%d" % i
    d["loads"].append(load)
json.dump({"cases": [d] * 32}, open(os.path.join(sys.argv[2], "heavy.json"), "w"))
PY
printf '{"cases": [%s]}' "$(cat "$FIXTURES/one-fixed.request.json")" > "$OUT/small-batch.json"
curl -s -o "$OUT/heavy-result.json" -w '%{http_code}' -H 'Content-Type: application/json' \
    --data-binary "@$OUT/heavy.json" "http://127.0.0.1:$PORT/v1/solve/batch" > "$OUT/heavy-status" &
heavy=$!
# Wait until it is queued (the gauge), then another batch finds the queue full.
queued=0
for i in $(seq 1 1200); do
    [ "$(metric gaussrx_batch_queue_depth)" = 1 ] && { queued=1; break; }
    sleep 0.05
done
check "the batch queue gauge shows the heavy batch queued" test "$queued" = 1
post /v1/solve/batch "$OUT/small-batch.json"
check "a batch while the queue is full is 503 overloaded" jis "$OUT/body" /error/code overloaded
check "... status 503" status_is 503
check "... with Retry-After" header_is Retry-After 1
http GET /healthz
check "GET /healthz is answered while the batch runs" status_is 200
check "... the refusal is counted" test "$(metric gaussrx_batches_rejected_total)" = 1
wait "$heavy"
check "the heavy batch completes with 200" test "$(cat "$OUT/heavy-status")" = 200
check "... with its 32 results" jis "$OUT/heavy-result.json" /results/31/index 31
stop_daemon
check "SIGTERM: gaussrxd exits 0" test "$DSTATUS" = 0
