#!/usr/bin/python3
"""Writes OUT (label,x,y,z) with every marker at the model's most static frame, from the CSV
`fbm convert CAPTURE X.csv` writes. Usage: static_frame.py CAPTURE_CSV MODEL_JSON OUT_CSV"""
import csv
import json
import sys


def main():
    capture, model_file, out = sys.argv[1:4]
    frame = json.load(open(model_file))["tdcb"]["static_frame"]  # 0-based row
    with open(capture) as f:
        reader = csv.reader(f)
        header = next(reader)
        for k, row in enumerate(reader):
            if k == frame:
                break
    labels = [h[:-2] for h in header[2::3]]
    with open(out, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["label", "x", "y", "z"])
        for i, label in enumerate(labels):
            w.writerow([label] + [row[2 + 3 * i + a] or "nan" for a in range(3)])


if __name__ == "__main__":
    main()
