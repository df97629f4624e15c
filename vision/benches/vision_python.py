"""Python baseline of the vision benchmark: the same steps as lava-vision (OpenCV INTER_AREA
resize of the 640x480 RGB frame, scale/mean/std from the model card, NCHW, onnxruntime run,
TargetNet detections filtered by the card's score threshold and their masks thresholded at the
network's resolution, as lava_vision::mask::Mask keeps them) on the same models and images.

usage: vision_python.py MODELS_DIR THREADS ROUNDS N_SCOOP IMAGE...   (the first N_SCOOP images
are the ScoopNet/DepthNet frames, the rest TargetNet frames)
prints {"scoopnet": [ms, ms, ...], "targetnet": [...], "depthnet": [...], "wide": [...],
"deep": [...]}, one value per call; wide = ScoopNet + TargetNet, deep = ScoopNet + DepthNet on
one frame. The Rust bench interleaves runs of this script with its own rounds and takes the
percentiles over all of them.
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
        return masks[keep][:, 0] >= card["decode"]["mask_threshold"]
    return out


def main():
    models, threads, rounds, n_scoop = Path(sys.argv[1]), int(sys.argv[2]), int(sys.argv[3]), int(sys.argv[4])
    images = [cv2.cvtColor(cv2.imread(p, cv2.IMREAD_COLOR), cv2.COLOR_BGR2RGB) for p in sys.argv[5:]]
    scoop_frames, target_frames = images[:n_scoop], images[n_scoop:]
    nets = {n: load(models, n, threads) for n in ("scoopnet", "targetnet", "depthnet")}
    for name, (card, sess) in nets.items():
        for _ in range(2):
            step(name, card, sess, images[0])

    def timed(name, rgb):
        card, sess = nets[name]
        t = time.perf_counter()
        step(name, card, sess, rgb)
        return (time.perf_counter() - t) * 1e3

    times = {k: [] for k in ("scoopnet", "targetnet", "depthnet", "wide", "deep")}
    for _ in range(rounds):
        for rgb in scoop_frames:
            s, d = timed("scoopnet", rgb), timed("depthnet", rgb)
            times["scoopnet"].append(s)
            times["depthnet"].append(d)
            times["deep"].append(s + d)
        for rgb in target_frames:
            s, t = timed("scoopnet", rgb), timed("targetnet", rgb)
            times["targetnet"].append(t)
            times["wide"].append(s + t)
    print(json.dumps(times))


if __name__ == "__main__":
    main()
