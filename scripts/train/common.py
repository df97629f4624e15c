"""Shared pieces of the three training scripts: datasets, the card's preprocessing, augmentation,
ONNX checks and the model card writer.

The preprocessing here is the contract with the Rust inference side (vision/models/*.card.toml):

    img = cv2.imread(path, cv2.IMREAD_COLOR)                 # BGR uint8, 640x480
    img = cv2.cvtColor(img, cv2.COLOR_BGR2RGB)
    img = cv2.resize(img, (W, H), interpolation=cv2.INTER_AREA)   # whole frame, aspect not kept
    x = img.astype(np.float32) * scale
    x = (x - mean[c]) / std[c]                               # per channel, RGB order
    x = x.transpose(2, 0, 1)[None]                           # NCHW, batch of 1

Augmentation (training only) acts on the 640x480 RGB frame before this.
"""

from __future__ import annotations

import csv
import hashlib
import json
import math
import os
import platform
import shutil
import subprocess
import sys
import time
from pathlib import Path

import cv2
import numpy as np

ROOT = Path(__file__).resolve().parents[2]
DATASETS = ROOT / "out" / "datasets"
MODELS = ROOT / "vision" / "models"
WEIGHTS = ROOT / "out" / "weights" / "mobilenet_v2-b0353104.pth"
PYTHON_CMD = ".venv-train/bin/python"

IMAGENET_MEAN = [0.485, 0.456, 0.406]
IMAGENET_STD = [0.229, 0.224, 0.225]
SCALE_U8 = 1.0 / 255.0

TRAIN_SEED = 1
HELDOUT_SEED = 2


def log(*args) -> None:
    print(time.strftime("%H:%M:%S"), *args, flush=True)


def set_threads(n: int = 2) -> None:
    import torch

    torch.set_num_threads(n)
    cv2.setNumThreads(1)


# ---------------------------------------------------------------- datasets


def simulator() -> str:
    """The simulator binary: $LAVA_SIM, /tmp/lava-sim-train (a frozen copy) or target/release/lava-sim."""
    built = ROOT / "target/release/lava-sim"
    for cand in (os.environ.get("LAVA_SIM"), "/tmp/lava-sim-train", str(built)):
        if cand and os.access(cand, os.X_OK):
            if cand == "/tmp/lava-sim-train" and built.exists() and built.stat().st_mtime > os.stat(cand).st_mtime:
                log(f"warning: {cand} is older than {built} (set LAVA_SIM to choose)")
            return cand
    sys.exit("no simulator: build target/release/lava-sim (cargo build --release -p lava-sim) or set LAVA_SIM")


def dataset_command(task: str, n: int, seed: int) -> str:
    return f"lava-sim dataset --task {task} --n {n} --seed {seed}"


def dataset_dir(task: str, seed: int) -> Path:
    return DATASETS / f"{task}-seed{seed}"


def _dataset_size(d: Path, task: str) -> int:
    try:
        if task == "targetnet":
            return len(json.loads((d / "annotations.json").read_text())["images"])
        with open(d / "labels.csv") as f:
            return sum(1 for _ in f) - 1
    except (OSError, ValueError, KeyError):
        return -1


def ensure_dataset(task: str, n: int, seed: int) -> Path:
    """The dataset directory out/datasets/<task>-seed<seed>, rendered if missing or of another size.

    Sample i depends only on (seed, i), so the first n samples of a larger set equal a set of n:
    a larger existing set is used as is (its first n samples are read)."""
    if seed >= 1000:
        sys.exit("seeds >= 1000 are reserved for the Rust evaluation")
    d = dataset_dir(task, seed)
    have = _dataset_size(d, task)
    if have >= n and len(list((d / "images").glob("*.png"))) >= n:
        return d
    if d.exists():
        shutil.rmtree(d)
    d.parent.mkdir(parents=True, exist_ok=True)
    sim = simulator()
    log(f"rendering {task} n={n} seed={seed} with {sim} (~5-8 images/s)")
    t0 = time.time()
    subprocess.run([sim, "dataset", "--task", task, "--n", str(n), "--seed", str(seed), "--out", str(d)], check=True)
    log(f"rendered in {time.time() - t0:.0f} s")
    return d


def read_labels_csv(d: Path, n: int) -> list[dict]:
    with open(d / "labels.csv") as f:
        rows = list(csv.DictReader(f))
    rows = rows[:n]
    for r in rows:
        r["path"] = str(d / r["file"])
    return rows


# ---------------------------------------------------------------- preprocessing (the card's)


def load_rgb(path: str) -> np.ndarray:
    img = cv2.imread(str(path), cv2.IMREAD_COLOR)
    if img is None:
        raise FileNotFoundError(path)
    return cv2.cvtColor(img, cv2.COLOR_BGR2RGB)


def preprocess_rgb(rgb: np.ndarray, w: int, h: int, scale: float, mean, std) -> np.ndarray:
    """RGB uint8 frame -> float32 CHW (no batch axis), exactly as the card describes."""
    img = cv2.resize(rgb, (w, h), interpolation=cv2.INTER_AREA)
    x = img.astype(np.float32) * np.float32(scale)
    x = (x - np.asarray(mean, np.float32)) / np.asarray(std, np.float32)
    return np.ascontiguousarray(x.transpose(2, 0, 1))


def preprocess_path(path: str, w: int, h: int, scale: float, mean, std) -> np.ndarray:
    """Image file -> float32 NCHW [1, 3, h, w]."""
    return preprocess_rgb(load_rgb(path), w, h, scale, mean, std)[None]


# ---------------------------------------------------------------- augmentation


def random_affine(rng: np.random.Generator, w: int = 640, h: int = 480, max_rot_deg: float = 180.0,
                  zoom: tuple[float, float] = (0.85, 1.15), flip: bool = True, shift_frac: float = 0.0) -> np.ndarray:
    """A 2x3 affine matrix: rotation about the frame centre, zoom, optional horizontal flip, shift."""
    ang = rng.uniform(-max_rot_deg, max_rot_deg)
    s = rng.uniform(*zoom)
    m = cv2.getRotationMatrix2D((w / 2.0, h / 2.0), ang, s)
    if flip and rng.random() < 0.5:
        # x' = w - x applied after the rotation
        m = np.array([[-1.0, 0.0, w], [0.0, 1.0, 0.0]]) @ np.vstack([m, [0.0, 0.0, 1.0]])
    if shift_frac > 0:
        m[0, 2] += rng.uniform(-shift_frac, shift_frac) * w
        m[1, 2] += rng.uniform(-shift_frac, shift_frac) * h
    return m


def warp(rgb: np.ndarray, m: np.ndarray, interp=cv2.INTER_LINEAR) -> np.ndarray:
    h, w = rgb.shape[:2]
    return cv2.warpAffine(rgb, m, (w, h), flags=interp, borderMode=cv2.BORDER_REFLECT_101)


def colour_jitter(rng: np.random.Generator, rgb: np.ndarray, amount: float = 0.08) -> np.ndarray:
    """Small brightness/contrast jitter (the renderer's lighting varies a little)."""
    a = 1.0 + rng.uniform(-amount, amount)
    b = rng.uniform(-amount, amount) * 255.0
    return np.clip(rgb.astype(np.float32) * a + b, 0, 255).astype(np.uint8)


# ---------------------------------------------------------------- files, cards


def sha256(path: Path) -> str:
    h = hashlib.sha256()
    with open(path, "rb") as f:
        for chunk in iter(lambda: f.read(1 << 20), b""):
            h.update(chunk)
    return h.hexdigest()


def machine() -> str:
    import torch

    return f"{os.cpu_count()} vCPU, no GPU, torch {torch.__version__.split('+')[0]} CPU ({platform.machine()})"


def _toml_value(v) -> str:
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, int):
        return str(v)
    if isinstance(v, float):
        if math.isnan(v) or math.isinf(v):
            raise ValueError("NaN/inf in card")
        r = repr(float(v))
        return r if ("." in r or "e" in r) else r + ".0"
    if isinstance(v, str):
        return json.dumps(v)  # a TOML basic string is JSON-compatible for these contents
    if isinstance(v, (list, tuple)):
        return "[" + ", ".join(_toml_value(x) for x in v) + "]"
    raise TypeError(f"card value {v!r}")


def write_card(path: Path, top: dict, input_: dict, outputs: list[dict], decode: dict, training: dict,
               metrics: dict) -> None:
    """Writes the model card (TOML) in the agreed layout and checks it parses back."""
    lines = []
    for k, v in top.items():
        lines.append(f"{k} = {_toml_value(v)}")
    lines.append("")
    lines.append("[input]")
    lines += [f"{k} = {_toml_value(v)}" for k, v in input_.items()]
    for o in outputs:
        lines.append("")
        lines.append("[[outputs]]")
        lines += [f"{k} = {_toml_value(v)}" for k, v in o.items()]
    for section, table in (("decode", decode), ("training", training), ("metrics", metrics)):
        lines.append("")
        lines.append(f"[{section}]")
        lines += [f"{k} = {_toml_value(v)}" for k, v in table.items()]
    text = "\n".join(lines) + "\n"
    import tomllib

    tomllib.loads(text)
    path.write_text(text)
    log(f"wrote {path}")


def onnx_file_checks(path: Path, max_mb: float = 30.0) -> float:
    import onnx

    model = onnx.load(str(path))
    onnx.checker.check_model(model)
    mb = path.stat().st_size / 1e6
    log(f"{path.name}: {mb:.2f} MB, opset {model.opset_import[0].version}")
    if mb > max_mb:
        sys.exit(f"{path} is {mb:.1f} MB > {max_mb} MB")
    return mb


def ort_session(path: Path):
    import onnxruntime as ort

    so = ort.SessionOptions()
    so.intra_op_num_threads = 2
    so.inter_op_num_threads = 1
    so.log_severity_level = 3  # the Mask R-CNN paste loop warns about its own dynamic shapes
    return ort.InferenceSession(str(path), so, providers=["CPUExecutionProvider"])


def nearest_bin(values, bins) -> np.ndarray:
    values = np.asarray(values, np.float64).reshape(-1, 1)
    b = np.asarray(bins, np.float64).reshape(1, -1)
    return b[0, np.argmin(np.abs(values - b), axis=1)]
