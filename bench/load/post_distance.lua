-- wrk script: POST one distance tool call per request over keep-alive
-- connections. SCENE, CLASS_A and CLASS_B come from the environment (run.sh
-- sets them). Counts non-200 replies so a run of errors is never reported as
-- throughput.
local scene = os.getenv("SCENE")
local class_a = os.getenv("CLASS_A")
local class_b = os.getenv("CLASS_B")

wrk.method = "POST"
wrk.path = "/v1/scenes/" .. scene .. "/tools/distance"
wrk.headers["Content-Type"] = "application/json"
wrk.body = string.format('{"class_a": "%s", "class_b": "%s"}', class_a, class_b)

local threads = {}

function setup(thread)
  table.insert(threads, thread)
end

function init(args)
  not_ok = 0
end

function response(status, headers, body)
  if status ~= 200 then
    not_ok = not_ok + 1
  end
end

function done(summary, latency, requests)
  local bad = 0
  for _, thread in ipairs(threads) do
    bad = bad + thread:get("not_ok")
  end
  io.write(string.format("calls: %d in %.2f s = %.0f calls/s; non-200 replies: %d\n",
                         summary.requests, summary.duration / 1e6,
                         summary.requests / (summary.duration / 1e6), bad))
end
