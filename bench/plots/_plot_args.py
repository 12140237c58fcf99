"""The command line every chart script in bench/plots shares: [CSV file | CSV folder] [output folder].

Both default to docs/images/ of this repository. scripts/regenerate_charts.sh passes two folders.
"""
import os
import sys

IMAGES = os.path.normpath(os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "docs", "images"))


def paths(csv_name=None):
    """(input, output folder) from sys.argv. With csv_name, a folder given (or defaulted) as the input becomes
    that file inside it; without, the input is returned as given (a folder the script globs itself)."""
    src = sys.argv[1] if len(sys.argv) > 1 else IMAGES
    dst = sys.argv[2] if len(sys.argv) > 2 else IMAGES
    if csv_name and os.path.isdir(src):
        src = os.path.join(src, csv_name)
    return src, dst
