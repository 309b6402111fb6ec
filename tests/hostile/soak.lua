-- wrk script of make soak (tests/hostile/soak.py):
--   wrk ... -s soak.lua URL -- MANIFEST KIND
-- MANIFEST: one request a line, "METHOD<TAB>PATH<TAB>CONTENT-TYPE<TAB>BODY-FILE"
-- ("-": none). Each connection takes them in turn, from a random start.
-- KIND "valid": every answer must be 200 with a solution (or batch results);
-- KIND "invalid": every answer must be a 4xx JSON error. done() prints one
-- "SOAK ..." line of counts that soak.py reads.

local reqs = {}
local kind = "valid"
local n = 0
local threads = {}
good, bad, s5xx, s200 = 0, 0, 0, 0
first_bad = ""

function setup(thread)
  table.insert(threads, thread)
end

function init(args)
  kind = args[2] or "valid"
  for line in io.lines(args[1]) do
    local m, p, ct, f = line:match("^(%S+)\t(%S+)\t(%S+)\t(%S+)$")
    if m then
      local body = nil
      if f ~= "-" then
        local fh = assert(io.open(f, "rb"))
        body = fh:read("*a")
        fh:close()
      end
      local headers = {}
      if ct ~= "-" then headers["Content-Type"] = ct:gsub("%%20", " ") end
      reqs[#reqs + 1] = wrk.format(m, p, headers, body)
    end
  end
  math.randomseed(os.time() + #reqs)
  n = math.random(#reqs)
end

function request()
  n = n % #reqs + 1
  return reqs[n]
end

function response(status, headers, body)
  if status >= 500 then s5xx = s5xx + 1 end
  if status == 200 then s200 = s200 + 1 end
  local ok
  if kind == "valid" then
    ok = status == 200 and (body:find('"status":"ok"', 1, true) ~= nil or body:find('{"results":[', 1, true) ~= nil)
  else
    ok = status >= 400 and status < 500 and body:find('"status":"error"', 1, true) ~= nil
  end
  if ok then
    good = good + 1
  else
    bad = bad + 1
    if first_bad == "" then first_bad = status .. " " .. body:sub(1, 120):gsub("%s", " ") end
  end
end

function done(summary, latency, requests)
  local g, b, f, ok200, fb = 0, 0, 0, 0, ""
  for _, t in ipairs(threads) do
    g = g + t:get("good")
    b = b + t:get("bad")
    f = f + t:get("s5xx")
    ok200 = ok200 + t:get("s200")
    if fb == "" then fb = t:get("first_bad") end
  end
  local e = summary.errors
  io.write(string.format("SOAK kind=%s requests=%d good=%d bad=%d s5xx=%d s200=%d connect=%d read=%d write=%d " ..
    "status=%d timeout=%d p50_ms=%.2f p99_ms=%.2f max_ms=%.2f first_bad=%s\n", kind, summary.requests, g, b, f,
    ok200, e.connect, e.read, e.write, e.status, e.timeout, latency:percentile(50) / 1000,
    latency:percentile(99) / 1000, latency.max / 1000, fb))
end
