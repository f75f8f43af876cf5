"""GraFT's lmms-eval files as lmms-eval's tooling reads them.

lmms-eval's table printer (lmms_eval.utils.make_table) needs pytablewriter,
which Debian does not package, so its code is not run here: read_table below
dereferences exactly what make_table dereferences on a results file (the
column's tasks, "n-shot", "higher_is_better", a task's "alias", each
"metric,filter" key, "%.4f" of a float value and "<metric>_stderr,<filter>"),
and fails where make_table would raise. The samples check reads what
lmms-eval's VSI-Bench breakdowns group by (each line's processed document,
with dataset, id, scene_name and question_type).
"""
import glob
import json
import os
import subprocess
import tempfile
import unittest

GRAFT = os.environ["GRAFT_CLI_BINARY"]
FIXTURES = os.environ["GRAFT_CLI_FIXTURES"]
STDERR_SUFFIXES = ("_stderr", "_stderr_clt", "_stderr_clustered")


def fmt_se(value):
    if value is None or value == "N/A":
        return "N/A"
    return "%.4f" % value


def read_table(result_dict, column="results"):
    rows = []
    for k in result_dict[column].keys():
        dic = dict(result_dict[column][k])
        n = str(result_dict.get("n-shot", " ").get(k, " "))
        higher_is_better = result_dict.get("higher_is_better", {}).get(k, {})
        if "alias" in dic:
            k = dic.pop("alias")
        for mf, v in sorted(dic.items()):
            m, _, f = mf.partition(",")
            if m.endswith(STDERR_SUFFIXES):
                continue
            hib = "↑" if higher_is_better.get(m) else ""
            v = "%.4f" % v if isinstance(v, float) else v
            rows.append([k, f, n, m, hib, v, fmt_se(dic.get(m + "_stderr," + f))])
    return rows


class ReadsGraftFiles(unittest.TestCase):
    def write(self, out):
        subprocess.run([GRAFT, "score", "--benchmark", "vsibench", "--output-format", "lmms-eval", "--model",
                        "lmms-lab/graft", "--output", out, os.path.join(FIXTURES, "vsibench_apartment_predictions.jsonl"),
                        os.path.join(FIXTURES, "vsibench_apartment.json")], check=True, capture_output=True)
        (results,) = glob.glob(os.path.join(out, "lmms-lab__graft", "*_results.json"))
        (samples,) = glob.glob(os.path.join(out, "lmms-lab__graft", "*_samples_vsibench.jsonl"))
        return results, samples

    def test_table_printer_reads_the_results(self):
        with tempfile.TemporaryDirectory() as out:
            results, _ = self.write(out)
            with open(results, encoding="utf-8") as f:
                doc = json.load(f)
        rows = read_table(doc, "results")
        self.assertIn(["vsibench", "none", "0", "vsibench_overall", "↑", "0.5333", "N/A"], rows)
        self.assertIn(["vsibench", "none", "0", "object_size_estimation_mra", "↑", "0.6000", "N/A"], rows)
        self.assertEqual(read_table(doc, "groups"), [])
        self.assertEqual(doc["n-samples"]["vsibench"], {"original": 3, "effective": 3})
        self.assertEqual(doc["versions"]["vsibench"], 0.0)
        self.assertIn("model", doc["config"])
        self.assertEqual(doc["configs"]["vsibench"]["metadata"]["graft_scoring"]["name"], "vsibench")

    def test_samples_carry_the_dataset_columns(self):
        with tempfile.TemporaryDirectory() as out:
            _, samples = self.write(out)
            with open(samples, encoding="utf-8") as f:
                lines = [json.loads(line) for line in f]
        self.assertEqual([s["doc_id"] for s in lines], [0, 1, 2])
        for s in lines:
            for key in ("target", "filtered_resps", "doc_hash"):
                self.assertIn(key, s)
            doc = s["vsibench_overall"]
            for key in ("dataset", "id", "scene_name", "question_type", "ground_truth", "prediction"):
                self.assertIn(key, doc)
            self.assertEqual(s["target"], doc["ground_truth"])
        by_type = {s["vsibench_overall"]["question_type"]: s["vsibench_overall"] for s in lines}
        self.assertEqual(by_type["object_size_estimation"]["MRA:.5:.95:.05"], 0.6)
        self.assertEqual(by_type["object_rel_direction_easy"]["accuracy"], 0.0)


if __name__ == "__main__":
    unittest.main()
