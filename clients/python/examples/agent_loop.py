"""An agent loop over GraFT's tools: the model sees GET /v1/tools as OpenAI function
definitions, picks a tool, GraFT runs it on the scene, and the model answers from the result.

    python3 clients/python/examples/agent_loop.py --graft http://127.0.0.1:8080 \\
        --model-url http://127.0.0.1:8000/v1 --model Qwen/Qwen2.5-VL-7B-Instruct \\
        --scene apartment "How far is the sofa from the tv?"

Any OpenAI-compatible server with tool calling works (vLLM with --enable-auto-tool-choice,
llama.cpp server with --jinja, Ollama, a hosted API); MODEL_API_KEY is sent when set.
Only the standard library and graft_client are used.
"""

import argparse
import json
import os
import sys
import urllib.request
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))  # graft_client without installing

from graft_client import GraftClient, GraftError  # noqa: E402


def chat(model_url: str, model: str, messages: list, tools: list) -> dict:
    body = {"model": model, "messages": messages, "tools": tools, "tool_choice": "auto", "temperature": 0}
    headers = {"Content-Type": "application/json"}
    if os.environ.get("MODEL_API_KEY"):
        headers["Authorization"] = "Bearer " + os.environ["MODEL_API_KEY"]
    request = urllib.request.Request(model_url.rstrip("/") + "/chat/completions", json.dumps(body).encode(),
                                     headers)
    with urllib.request.urlopen(request, timeout=120) as reply:
        return json.loads(reply.read())["choices"][0]["message"]


def run(graft: GraftClient, model_url: str, model: str, scene_id: str, question: str, max_turns: int = 4) -> str:
    tools = graft.tools()
    messages = [{"role": "system", "content": f"Answer questions about 3D scene '{scene_id}'. "
                                              "Call a tool for any measurement; answer briefly."},
                {"role": "user", "content": question}]
    for _ in range(max_turns):
        message = chat(model_url, model, messages, tools)
        calls = message.get("tool_calls") or []
        if not calls:
            return message.get("content") or ""
        messages.append({"role": "assistant", "content": message.get("content"), "tool_calls": calls})
        for call in calls:
            name = call["function"]["name"]
            try:
                result = graft.tool(scene_id, name, json.loads(call["function"]["arguments"] or "{}"))["result"]
            except (GraftError, ValueError) as e:  # the model sees its mistake and may try again
                result = {"error": str(e)}
            messages.append({"role": "tool", "tool_call_id": call["id"], "content": json.dumps(result)})
    return "(no answer after %d turns)" % max_turns


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("question")
    parser.add_argument("--graft", default="http://127.0.0.1:8080")
    parser.add_argument("--graft-key", default=os.environ.get("GRAFT_API_KEY"))
    parser.add_argument("--model-url", default="http://127.0.0.1:8000/v1")
    parser.add_argument("--model", required=True)
    parser.add_argument("--scene", required=True)
    args = parser.parse_args()
    print(run(GraftClient(args.graft, api_key=args.graft_key), args.model_url, args.model, args.scene, args.question))


if __name__ == "__main__":
    main()
