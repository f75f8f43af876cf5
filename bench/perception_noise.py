#!/usr/bin/env python3
"""How the rules backbone degrades on detected graphs (issue 30's noise study).

From ground-truth graphs it makes "detections" in mmdetection3d's prediction
JSON (what `"kind": "mmdet3d"` reads: bottom-centre, gravity-aligned boxes with
a yaw), with documented noise, loads each noise level into a real
graft-server through a manifest's "detections", runs `graft eval` (rules
backbone) and prints the per-task scores next to the ground-truth run.

Scenes: the VSI-Bench meta scenes that have questions in ../shared (their own
questions and ground truth), and the bundled sample apartment, whose
questions are VSI-Bench templates (counts, sizes, distances, room size) asked
of its graph, with the ground-truth run's answers as the reference (so its
ground-truth row is 100 by construction).

Noise levels (one seeded draw each, --seed):
  clean     the boxes made gravity-aligned (a VSI-Bench box's most vertical
            axis becomes up, its height the corners' span, its yaw the next
            axis's heading), nothing else; no declared counts, no room size
  jitter5/10/20  clean, plus Gaussian noise of sigma 5/10/20 cm on each centre
            coordinate and on each size (sizes kept >= 2 cm)
  drop10    clean, each object dropped with probability 0.1
  dup10     clean, 10% of the objects listed again, shifted by N(0, 5 cm),
            at a lower score (NMS at IoU 0.25 should remove most)
  fp10      clean, plus 10% more boxes of the scene's classes at random
            positions inside the objects' bounds (sizes of a random instance)
  all10     jitter10 + drop10 + dup10 + fp10

Usage (from the repository root, after scripts/build.sh):
  python3 bench/perception_noise.py [--shared ../shared] [--seed 1] [--keep DIR]
"""
import argparse
import json
import math
import os
import random
import shutil
import socket
import subprocess
import sys
import tempfile
import time
import urllib.request

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
SERVER = os.path.join(ROOT, "build", "server", "graft-server")
CLI = os.path.join(ROOT, "build", "clients", "cli", "graft")
CONFIG = os.path.join(ROOT, "config", "graft.json")
LEVELS = ["clean", "jitter5", "jitter10", "jitter20", "drop10", "dup10", "fp10", "all10"]
TASKS = [
    ("object_counting", "object_counting_mra"),
    ("object_abs_distance", "object_abs_distance_mra"),
    ("object_size_estimation", "object_size_estimation_mra"),
    ("room_size_estimation", "room_size_estimation_mra"),
    ("object_rel_distance", "object_rel_distance_accuracy"),
    ("object_rel_direction", "object_rel_direction_accuracy"),
    ("route_planning", "route_planning_accuracy"),
    ("overall", "vsibench_overall"),
]


# --- Ground truth as gravity-aligned boxes -----------------------------------

def vsibench_boxes(scene):
    """(label, centre, size, yaw) per box of a VSI-Bench meta scene."""
    boxes = []
    for label, items in scene["object_bbox"].items():
        for b in items:
            a = b["normalizedAxes"]
            axes = [a[0:3], a[3:6], a[6:9]]  # one box axis per row
            ext = b["axesLengths"]
            up = max(range(3), key=lambda k: abs(axes[k][2]))
            height = sum(ext[k] * abs(axes[k][2]) for k in range(3))
            others = [k for k in range(3) if k != up]
            heading = axes[others[0]]
            yaw = math.atan2(heading[1], heading[0])
            size = [ext[others[0]], ext[others[1]], height]
            boxes.append((label, list(b["centroid"]), size, yaw))
    return boxes


def native_boxes(scene):
    boxes = []
    for o in scene["objects"]:
        w, x, y, z = o["box"]["rotation"]
        boxes.append((o["class"], list(o["box"]["center"]), list(o["box"]["extents"]), 2 * math.atan2(z, w)))
    return boxes


def noisy(boxes, level, rng):
    sigma = {"jitter5": 0.05, "jitter10": 0.10, "jitter20": 0.20, "all10": 0.10}.get(level, 0.0)
    out = []
    for label, c, s, yaw in boxes:
        if level in ("drop10", "all10") and rng.random() < 0.1:
            continue
        c = [v + rng.gauss(0, sigma) for v in c] if sigma else list(c)
        s = [max(0.02, v + rng.gauss(0, sigma)) for v in s] if sigma else list(s)
        out.append((label, c, s, yaw, 0.9))
    if level in ("dup10", "all10"):
        for label, c, s, yaw, _ in rng.sample(out, max(1, round(0.1 * len(out)))):
            out.append((label, [v + rng.gauss(0, 0.05) for v in c], s, yaw, 0.7))
    if level in ("fp10", "all10"):
        lo = [min(b[1][k] for b in boxes) for k in range(3)]
        hi = [max(b[1][k] for b in boxes) for k in range(3)]
        for _ in range(max(1, round(0.1 * len(boxes)))):
            label, _, s, _ = rng.choice(boxes)
            c = [rng.uniform(lo[k], hi[k]) for k in range(3)]
            out.append((label, c, list(s), rng.uniform(-math.pi, math.pi), 0.8))
    return out


def mmdet3d_json(boxes, classes):
    """What mmdet3d's inferencer dumps: bottom centre, sizes, yaw about +z."""
    return {
        "labels_3d": [classes.index(b[0]) for b in boxes],
        "scores_3d": [b[4] for b in boxes],
        "bboxes_3d": [[b[1][0], b[1][1], b[1][2] - b[2][2] / 2, b[2][0], b[2][1], b[2][2], b[3]] for b in boxes],
        "box_type_3d": "Depth",
    }


def write_level(folder, scenes, level, rng):
    """scenes: id -> (boxes, dataset). Writes preds/<id>.json and manifest.json."""
    os.makedirs(os.path.join(folder, "preds"), exist_ok=True)
    entries = {}
    for scene_id, (boxes, dataset) in scenes.items():
        classes = sorted({b[0] for b in boxes})
        with open(os.path.join(folder, "preds", scene_id + ".json"), "w") as f:
            json.dump(mmdet3d_json(noisy(boxes, level, rng), classes), f)
        entries[scene_id] = {"kind": "mmdet3d", "predictions": "preds/%s.json" % scene_id, "dataset": dataset,
                             "labels": {str(i): c for i, c in enumerate(classes)}}
    with open(os.path.join(folder, "manifest.json"), "w") as f:
        json.dump({"format": "graft.manifest/1", "detections": entries}, f)


# --- Questions for the sample apartment ---------------------------------------

def apartment_questions(scene):
    counts = {}
    for o in scene["objects"]:
        counts[o["class"]] = counts.get(o["class"], 0) + 1
    single = sorted(c for c, n in counts.items() if n == 1)
    qs = []
    for c in sorted(counts):
        qs.append(("object_counting", "How many %s(s) are in this room?" % c, []))
    for c in single:
        qs.append(("object_size_estimation", "What is the length of the longest dimension (length, width, or height) "
                   "of the %s, measured in centimeters?" % c, []))
    for a, b in zip(single, single[1:] + single[:1]):
        qs.append(("object_abs_distance", "Measuring from the closest point of each object, what is the direct "
                   "distance between the %s and the %s (in meters)?" % (a, b), []))
    for i, target in enumerate(single[:8]):
        opts = [single[(i + k) % len(single)] for k in (1, 3, 5, 7)]
        qs.append(("object_rel_distance", "Measuring from the closest point of each object, which of these objects "
                   "(%s) is the closest to the %s?" % (", ".join(opts), target),
                   ["%s. %s" % ("ABCD"[k], o) for k, o in enumerate(opts)]))
    qs.append(("room_size_estimation", "What is the size of this room (in square meters)? If multiple rooms are "
               "shown, estimate the size of the combined space.", []))
    return [{"dataset": "sample", "scene_name": scene["scene_id"], "question": q, "question_type": t,
             "ground_truth": "0", "options": o} for t, q, o in qs]


# --- Running a server and graft eval -----------------------------------------

def free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def run_eval(scene_paths, question_files, out_dir):
    port = free_port()
    os.makedirs(os.path.dirname(out_dir), exist_ok=True)
    log = open(out_dir + ".server.log", "w")
    server = subprocess.Popen([SERVER, "--config", CONFIG, "--host", "127.0.0.1", "--port", str(port), "--scenes"]
                              + scene_paths, stdout=log, stderr=log)
    try:
        url = "http://127.0.0.1:%d" % port
        for _ in range(600):
            try:
                if urllib.request.urlopen(url + "/ready", timeout=1).status == 200:
                    break
            except Exception:
                time.sleep(0.1)
        subprocess.run([CLI, "eval", "--server", url, "--backbone", "rules", "--concurrency", "4",
                        "--output", out_dir] + question_files, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        with open(os.path.join(out_dir, "results.json")) as f:
            results = json.load(f)
        samples = [json.loads(line) for line in open(os.path.join(out_dir, "samples_vsibench.jsonl"))]
        return results, samples
    finally:
        server.terminate()
        server.wait()


def scores(results):
    percent = results["results_percent"]["vsibench"]
    return [percent.get(key + ",none") for _, key in TASKS]


def table(title, rows):
    print("\n### " + title + "\n")
    print("| run | " + " | ".join(t for t, _ in TASKS) + " |")
    print("| --- " * (len(TASKS) + 1) + "|")
    for name, values in rows:
        cells = ["-" if v is None else "%.1f" % v for v in values]
        print("| %s | %s |" % (name, " | ".join(cells)))


def study(title, gt_paths, scenes, questions, work, seed):
    rows = []
    gt, _ = run_eval(gt_paths, questions, os.path.join(work, "ground_truth"))
    rows.append(("ground truth", scores(gt)))
    for level in LEVELS:
        folder = os.path.join(work, level)
        write_level(folder, scenes, level, random.Random("%s-%s" % (seed, level)))
        results, _ = run_eval([os.path.join(folder, "manifest.json")], questions, os.path.join(folder, "run"))
        rows.append((level, scores(results)))
    table(title, rows)


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--shared", default=os.path.join(ROOT, "..", "shared"))
    parser.add_argument("--seed", default="1")
    parser.add_argument("--keep", help="folder to keep the generated files and runs in")
    args = parser.parse_args()
    work = args.keep or tempfile.mkdtemp(prefix="graft-perception-")
    os.makedirs(work, exist_ok=True)
    try:
        qdir = os.path.join(args.shared, "data", "vsibench", "questions")
        question_files = sorted(os.path.join(qdir, f) for f in os.listdir(qdir) if f.endswith(".json"))
        wanted = {json.load(open(f))["scene_name"] for f in question_files}
        meta_file = os.path.join(args.shared, "data", "vsibench", "meta", "scannet_meta_info_val.json")
        meta = json.load(open(meta_file))
        scenes = {s: (vsibench_boxes(meta[s]), "scannet") for s in sorted(wanted)}
        study("VSI-Bench meta scenes with questions (%d questions, %d scenes)" %
              (sum(len(json.load(open(f))["questions"]) for f in question_files), len(scenes)),
              [meta_file], scenes, question_files, os.path.join(work, "vsibench"), args.seed)

        # The apartment: its questions' reference answers are the ground-truth run's.
        apartment_file = os.path.join(ROOT, "data", "sample", "apartment", "scene.json")
        apartment = json.load(open(apartment_file))
        folder = os.path.join(work, "apartment")
        os.makedirs(folder, exist_ok=True)
        qfile = os.path.join(folder, "questions.json")
        qs = apartment_questions(apartment)
        json.dump({"scene_name": apartment["scene_id"], "questions": qs}, open(qfile, "w"))
        _, samples = run_eval([apartment_file], [qfile], os.path.join(folder, "reference"))
        # Only what the ground-truth run answered from the graph is a reference.
        by_question = {s["question"]: s for s in samples}
        answered = [q for q in qs if by_question[q["question"]].get("status") == 200
                    and not by_question[q["question"]].get("needs_model", False)]
        for q in answered:
            q["ground_truth"] = str(by_question[q["question"]]["prediction"])
        qs = answered
        json.dump({"scene_name": apartment["scene_id"], "questions": qs}, open(qfile, "w"))
        study("Sample apartment (%d template questions; reference: the ground-truth run's answers)" % len(qs),
              [apartment_file], {apartment["scene_id"]: (native_boxes(apartment), "sample")}, [qfile], folder,
              args.seed)
    finally:
        if not args.keep:
            shutil.rmtree(work, ignore_errors=True)


if __name__ == "__main__":
    sys.exit(main())
