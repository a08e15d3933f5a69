"""What the walkreach plot scripts share (docs/host.md "Plots"): loading the CSV and JSON
files the host tools write (host/common/csv_writer.hpp, json_file.hpp), the HRP-2 sole
outline, figures sized to their content, and saving.

A script imports it with
    sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "common"))
    import plotting
and is run by host/common/plot_script.cpp as `python3 SCRIPT DIR`.
"""
import csv
import json
import math

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402,F401  (re-exported for the scripts)
import numpy as np  # noqa: E402

SOLE_LENGTH, SOLE_WIDTH = 0.2172, 0.1380  # [m] the HRP-2 sole (docs/model.md "Sources")


def _lines(f):
    """The file's lines without the "# " preamble comments CsvWriter writes before the header."""
    return (line for line in f if not line.startswith("#"))


def read_csv(path):
    """A numeric CSV as (header, rows): rows is an (n, columns) float array."""
    with open(path) as f:
        reader = csv.reader(_lines(f))
        header = next(reader)
        rows = np.array([[float(x) for x in r] for r in reader if r])
    if rows.size == 0:
        rows = np.zeros((0, len(header)))
    return header, rows


def read_columns(path):
    """A CSV with text columns as a dict: name -> float array, or a list of str when a cell
    of that column is not a number."""
    with open(path) as f:
        reader = csv.DictReader(_lines(f))
        records = list(reader)
        names = reader.fieldnames or []
    columns = {}
    for name in names:
        cells = [r[name] for r in records]
        try:
            columns[name] = np.array([float(c) for c in cells])
        except ValueError:
            columns[name] = cells
    return columns


def read_json(path):
    """A JSON file as a dict ({} if absent or unreadable)."""
    try:
        with open(path) as f:
            return json.load(f)
    except (OSError, ValueError):
        return {}


def sole_outline(x, y, yaw, length=SOLE_LENGTH, width=SOLE_WIDTH):
    """Closed outline (xs, ys) of a sole centred at (x, y), turned by yaw."""
    hx, hy = length / 2, width / 2
    pts = [(hx, hy), (-hx, hy), (-hx, -hy), (hx, -hy), (hx, hy)]
    c, s = math.cos(yaw), math.sin(yaw)
    return [x + c * a - s * b for a, b in pts], [y + s * a + c * b for a, b in pts]


def top_view_height(xs, ys, width, margin=0.15, least=1.5, most=8.0):
    """Height [in] of an equal-aspect top view `width` inches wide that holds the points
    (xs, ys) with `margin` metres around them, so the view has no empty half."""
    span_x = (max(xs) - min(xs)) + 2 * margin
    span_y = (max(ys) - min(ys)) + 2 * margin
    return min(most, max(least, width * span_y / max(span_x, 1e-9)))


def save(fig, path, dpi=100, rect=None):
    """Lays the figure out, writes it and frees it."""
    if rect is None:
        fig.tight_layout()
    else:
        fig.tight_layout(rect=rect)
    fig.savefig(path, dpi=dpi)
    plt.close(fig)
