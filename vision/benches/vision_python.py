"""Python baseline of the vision benchmark: the same steps as lava-vision (OpenCV INTER_AREA
resize of the 640x480 RGB frame, scale/mean/std from the model card, NCHW, onnxruntime run,
TargetNet masks upsampled to 640x480 and thresholded) on the same models and images.

usage: vision_python.py MODELS_DIR THREADS ROUNDS IMAGE...
prints {"scoopnet": [p50_ms, p99_ms], "targetnet": [...], "depthnet": [...]}
"""
import json
import sys
import time
import tomllib
from pathlib import Path

import cv2
import numpy as np
import onnxruntime as ort


def load(models: Path, name: str, threads: int):
    card = tomllib.loads((models / f"{name}.card.toml").read_text())
    opts = ort.SessionOptions()
    opts.intra_op_num_threads = threads
    opts.log_severity_level = 3
    sess = ort.InferenceSession(str(models / card["onnx"]), opts, providers=["CPUExecutionProvider"])
    return card, sess


def preprocess(card, rgb):
    _, _, h, w = card["input"]["shape"]
    small = cv2.resize(rgb, (w, h), interpolation=cv2.INTER_AREA).astype(np.float32)
    x = small * card["input"]["scale"]
    x = (x - np.array(card["input"]["mean"], np.float32)) / np.array(card["input"]["std"], np.float32)
    return np.ascontiguousarray(x.transpose(2, 0, 1)[None])


def step(name, card, sess, rgb):
    x = preprocess(card, rgb)
    out = sess.run(None, {card["input"]["name"]: x})
    if name == "targetnet":
        boxes, labels, scores, masks = out
        keep = scores >= card["decode"]["score_threshold"]
        for m in masks[keep]:
            big = cv2.resize(m[0], (640, 480), interpolation=cv2.INTER_LINEAR)
            _ = big >= card["decode"]["mask_threshold"]
    return out


def main():
    models, threads, rounds = Path(sys.argv[1]), int(sys.argv[2]), int(sys.argv[3])
    images = [cv2.cvtColor(cv2.imread(p, cv2.IMREAD_COLOR), cv2.COLOR_BGR2RGB) for p in sys.argv[4:]]
    nets = {n: load(models, n, threads) for n in ("scoopnet", "targetnet", "depthnet")}
    for name, (card, sess) in nets.items():
        for _ in range(2):
            step(name, card, sess, images[0])
    times = {n: [] for n in nets}
    for _ in range(rounds):
        for rgb in images:
            for name, (card, sess) in nets.items():
                t = time.perf_counter()
                step(name, card, sess, rgb)
                times[name].append((time.perf_counter() - t) * 1e3)
    print(json.dumps({n: [float(np.percentile(v, 50)), float(np.percentile(v, 99))] for n, v in times.items()}))


if __name__ == "__main__":
    main()
