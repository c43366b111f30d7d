#!/usr/bin/python3
"""Fig. 3a of the seed paper: the tree of groups with its votes, as `fbm infer --dot` writes it,
rendered by Graphviz (Debian's graphviz, installed by ./fbm.sh figures).
Usage: fig3a_tree.py CASE_DIR  (writes CASE_DIR/fig3a_tree.{png,svg} from CASE_DIR/tree.dot)"""
import os
import subprocess
import sys


def main():
    case = sys.argv[1]
    for ext in ("png", "svg"):
        subprocess.run(["dot", "-T" + ext, "-Gdpi=110" if ext == "png" else "-Gdpi=72", os.path.join(case, "tree.dot"),
                        "-o", os.path.join(case, "fig3a_tree." + ext)], check=True)


if __name__ == "__main__":
    main()
