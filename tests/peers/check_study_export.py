#!/usr/bin/python3
"""Reads a study export (`swarmpilot study export`) with pandas, an independent reader, and
checks what a statistician relies on: every table parses, its row count is what was flown and
answered, every column is in the codebook with its file, required columns have no missing
value, numeric columns are numeric, the long table holds exactly the wide table's measures,
and a trial's measures are those of its session (values given on the command line).

Exit 0 when all holds; 1 with one line per problem otherwise."""
import argparse
import json
import math
import sys

import pandas as pd

TABLES = ["trials_wide.csv", "trials_long.csv", "participants.csv", "answers.csv"]
KEY = ["participant", "group", "trial_id", "position", "attempt", "block", "repetition",
       "condition", "training", "state"]


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("folder")
    ap.add_argument("--trials", type=int, required=True)
    ap.add_argument("--answers", type=int, required=True)
    ap.add_argument("--session", type=int, required=True)
    ap.add_argument("--mean-mu", type=float, required=True)
    ap.add_argument("--robot-contacts", type=int, required=True)
    a = ap.parse_args()
    problems = []

    codebook = pd.read_csv(f"{a.folder}/codebook.csv", dtype=str, keep_default_na=False)
    for column in ["file", "column", "meaning", "unit", "range", "source", "required"]:
        if column not in codebook.columns:
            problems.append(f"codebook.csv lacks the column {column}")
    tables = {name: pd.read_csv(f"{a.folder}/{name}") for name in TABLES}
    for name, table in tables.items():
        entries = codebook[codebook["file"] == name]
        described = set(entries["column"])
        for column in table.columns:
            if column not in described:
                problems.append(f"{name}: column {column} is not in the codebook")
        for column in described - set(table.columns):
            problems.append(f"{name}: the codebook's {column} is not in the table")
        for column in entries[entries["required"] == "1"]["column"]:
            if column in table.columns and table[column].isna().any():
                problems.append(f"{name}: required column {column} has a missing value")

    wide, long = tables["trials_wide.csv"], tables["trials_long.csv"]
    if len(wide) != a.trials:
        problems.append(f"trials_wide.csv has {len(wide)} rows, not {a.trials}")
    if len(tables["answers.csv"]) != a.answers:
        problems.append(f"answers.csv has {len(tables['answers.csv'])} rows, not {a.answers}")
    measures = [c for c in wide.columns
                if c not in KEY + ["end_reason", "abort_reason", "started_at", "ended_at",
                                   "protocol_hash", "session_id"]]
    for column in measures + ["trial_id", "position", "attempt", "session_id"]:
        if not pd.api.types.is_numeric_dtype(wide[column]) and not wide[column].isna().all():
            problems.append(f"trials_wide.csv: {column} is not numeric ({wide[column].dtype})")
    expected_long = int(wide[measures].notna().sum().sum())
    if len(long) != expected_long:
        problems.append(f"trials_long.csv has {len(long)} rows, the wide table {expected_long} "
                        "values")
    pivot = long.pivot_table(index="trial_id", columns="measure", values="value")
    for _, row in wide.iterrows():
        for m in measures:
            if not math.isnan(row[m]) and not math.isclose(pivot.loc[row["trial_id"], m],
                                                          row[m], rel_tol=1e-9, abs_tol=1e-12):
                problems.append(f"trial {row['trial_id']}: {m} differs between long and wide")

    trial = wide[wide["session_id"] == a.session]
    if len(trial) != 1:
        problems.append(f"no single trial of session {a.session}")
    else:
        row = trial.iloc[0]
        if not math.isclose(row["mean_mu"], a.mean_mu, rel_tol=1e-9, abs_tol=1e-12):
            problems.append(f"mean_mu {row['mean_mu']} is not the session's {a.mean_mu}")
        if int(row["robot_contacts"]) != a.robot_contacts:
            problems.append(f"robot_contacts {row['robot_contacts']} is not {a.robot_contacts}")
        if row["verified"] != 1:
            problems.append("the trial's replay was not verified")
        if not 0 <= row["nasa_tlx"] <= 100:
            problems.append(f"nasa_tlx {row['nasa_tlx']} is outside 0-100")

    protocol = json.load(open(f"{a.folder}/protocol.json"))
    if protocol.get("study") != "fig6_links_down":
        problems.append("protocol.json is not the study's protocol")

    for p in problems:
        print(p)
    print(f"{len(wide)} trials, {len(long)} long rows, {len(measures)} measures, "
          f"{len(codebook)} codebook entries: {'ok' if not problems else 'PROBLEMS'}")
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
