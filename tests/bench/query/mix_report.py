#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""The query mix's table: per scale, every query's median per engine, rkg's ratio to the
fastest HTTP peer, whether rkg's rows agree with each peer's, and the geometric means.

  mix_report.py --raw RESULTS/raw-DATE --queries DIR --kit RKG_BENCH_DIR [--json OUT]

Rows are compared as multisets of normalised terms (the kit's bench_common: numbers and
dateTimes by value, blank nodes as one label); in order when the outermost query has ORDER BY.
GROUP_CONCAT values are compared as multisets of their parts (the order of concatenation is
not defined by SPARQL).
"""
import argparse
import glob
import json
import math
import os
import re
import sys

HTTP_PEERS = ["virtuoso", "oxigraph_http"]
REFERENCE = ["oxigraph"]  # in process, for reference only
OURS = "rkg"


def gmean(xs):
    xs = [x for x in xs if x and x > 0]
    return math.exp(sum(math.log(x) for x in xs) / len(xs)) if xs else None


def strip_comments(text):
    return "\n".join(l for l in text.splitlines() if not l.lstrip().startswith("#"))


def outer_order_by(text):
    body = strip_comments(text)
    return "ORDER BY" in body[body.rfind("}") + 1:].upper()


def concat_separators(text):
    if "GROUP_CONCAT" not in text.upper():
        return []
    seps = re.findall(r'separator\s*=\s*"([^"]*)"', text, re.I)
    return seps or [" "]


def canon(bc, dump, seps):
    rows = bc.canon_rows(dump)
    if not seps:
        return rows
    out = []
    for r in rows:
        cells = []
        for c in r.split("\t"):
            if c.startswith('"') and c.endswith('"'):
                v = c[1:-1]
                for s in seps:
                    if s and s in v:
                        v = s.join(sorted(v.split(s)))
                c = '"' + v + '"'
            cells.append(c)
        out.append("\t".join(cells))
    return out


def load(raw, bc):
    runs = {}
    for p in sorted(glob.glob(os.path.join(raw, "*.json"))):
        m = re.match(r"^([a-z0-9_]+)-(\d+)$", os.path.basename(p)[:-5])
        if not m:
            continue
        with open(p) as f:
            r = json.load(f)
        dumps = {}
        for dp in glob.glob(os.path.join(p[:-5] + ".dumps", "*.json")):
            with open(dp) as f:
                dumps[os.path.basename(dp)[:-5]] = json.load(f)
        r["_dumps"] = dumps
        runs[(m.group(1), int(m.group(2)))] = r
    return runs


def fmt(x):
    if x is None:
        return "–"
    return "%.2f" % x if x < 10 else "%.1f" % x if x < 100 else "%.0f" % x


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--raw", required=True)
    ap.add_argument("--queries", required=True)
    ap.add_argument("--kit", required=True)
    ap.add_argument("--json")
    args = ap.parse_args()
    sys.path.insert(0, args.kit)
    import bench_common as bc  # noqa: E402
    queries = dict(bc.load_queries(args.queries))
    runs = load(args.raw, bc)
    scales = sorted({s for _, s in runs})
    summary = {}
    for scale in scales:
        engines = [e for e in [OURS] + HTTP_PEERS + REFERENCE if (e, scale) in runs]
        peers = [e for e in HTTP_PEERS if (e, scale) in runs]
        print("\n### Query mix at %d tasks (%s)\n" % (scale, ", ".join(engines)))
        floor = {e: (runs[(e, scale)].get("http_floor") or {}).get("median_ms") for e in engines}
        print("HTTP floor (ASK {}) median ms: " +
              ", ".join("%s %s" % (e, fmt(floor[e])) for e in engines if floor[e] is not None) + "\n")
        print("| query | " + " | ".join(e + (" (in process)" if e in REFERENCE else "") + " ms" for e in engines) +
              " | rkg / fastest HTTP peer | rows | rows agree |")
        print("|---" * (len(engines) + 4) + "|")
        gm = {e: [] for e in engines}
        wins, losses, disagree, rows_out = 0, [], [], []
        for q in sorted(queries):
            med = {}
            for e in engines:
                st = runs[(e, scale)].get("queries", {}).get(q) or {}
                med[e] = st.get("median_ms") if not st.get("error") else None
            best_peer = min((med[e] for e in peers if med[e] is not None), default=None)
            ratio = med.get(OURS) / best_peer if med.get(OURS) is not None and best_peer else None
            if ratio is not None:
                if ratio <= 1.0:
                    wins += 1
                else:
                    losses.append((q, ratio))
            if all(med[e] is not None for e in [OURS] + peers):
                for e in engines:
                    gm[e].append(med[e])
            # agreement
            seps = concat_separators(queries[q])
            ordered = outer_order_by(queries[q])
            ours = runs.get((OURS, scale), {}).get("_dumps", {}).get(q)
            verdicts, n = [], None
            if ours is not None:
                a = canon(bc, ours, seps)
                n = bc.result_count(ours)
                for e in peers + [r for r in REFERENCE if (r, scale) in runs]:
                    d = runs[(e, scale)]["_dumps"].get(q)
                    if d is None:
                        continue
                    b = canon(bc, d, seps)
                    same = (a == b) if ordered else (sorted(a) == sorted(b))
                    verdicts.append((e, same, bc.result_count(d)))
            if verdicts and all(s for _, s, _ in verdicts):
                agree = "yes" + (" (ordered)" if ordered else "")
            elif verdicts:
                agree = "; ".join("%s %s%s" % ("=" if s else "≠", e, "" if s else " (%d rows)" % c)
                                  for e, s, c in verdicts)
                if not any(s for e, s, _ in verdicts if e in peers):
                    disagree.append(q)
            else:
                agree = "–"
            rows_out.append({"query": q, "median_ms": med, "ratio": ratio, "rows": n, "agree": agree})
            print("| %s | %s | %s | %s | %s |" % (q, " | ".join(fmt(med[e]) for e in engines),
                                                 ("%.2f" % ratio) if ratio is not None else "–",
                                                 n if n is not None else "–", agree))
        g = {e: gmean(gm[e]) for e in engines}
        best_gm = min((g[e] for e in peers if g[e]), default=None)
        print("| **geometric mean** (%d queries every HTTP engine answered) | %s | %s | | |" % (
            len(gm.get(OURS, [])), " | ".join(fmt(g[e]) for e in engines),
            ("%.2f" % (g[OURS] / best_gm)) if g.get(OURS) and best_gm else "–"))
        print("\nrkg at or below the fastest HTTP peer on %d of %d queries; geometric mean %s of the best HTTP "
              "peer's (target <= 0.33)." % (wins, wins + len(losses),
                                            ("%.2f" % (g[OURS] / best_gm)) if g.get(OURS) and best_gm else "–"))
        if losses:
            print("Slower than the fastest HTTP peer: " +
                  ", ".join("%s %.2fx" % (q, r) for q, r in sorted(losses, key=lambda x: -x[1])) + ".")
        if disagree:
            print("rkg agrees with no HTTP peer on: " + ", ".join(disagree) + ".")
        summary[scale] = {"rows": rows_out, "geomean_ms": g, "wins": wins, "losses": losses}
    if args.json:
        with open(args.json, "w") as f:
            json.dump(summary, f, indent=1)


if __name__ == "__main__":
    main()
