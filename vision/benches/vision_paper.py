"""Paper-style baseline of the vision benchmark: the stack the LAVA paper describes, in PyTorch
eager on CPU, on the same frames as the Rust pipeline:

* TargetNet: torchvision Mask R-CNN ResNet-50-FPN (the paper's kind of network) with its default
  transform (the 640x480 frame resized to 800 px on the short side), 5 classes, at most 10
  detections per image (a trained network keeps a handful; random weights would otherwise send
  up to 100 to the mask head) and masks pasted at the frame's size;
* ScoopNet: torchvision MobileNetV2 + GAP + dense 128 + dense 1 at 224x224;
* DepthNet: the conv 32/64/128 CNN of vision/models/depthnet.card.toml at 128x96.

Weights are random (timing only: no checkpoint of the paper is published, and the cost of a
forward pass does not depend on the weights except through the number of detections, capped
as above). Preprocessing with torch (resize with antialias, normalisation), from the decoded
RGB frame, as the Rust and Python onnxruntime benches start.

usage: vision_paper.py THREADS ROUNDS N_SCOOP IMAGE...   (the first N_SCOOP images are the
ScoopNet/DepthNet frames, the rest TargetNet frames; Mask R-CNN runs one round)
prints {"scoopnet": [p50_ms, p99_ms], "targetnet": [...], "depthnet": [...], "wide": [...],
"deep": [...]}; wide = ScoopNet + TargetNet, deep = ScoopNet + DepthNet on one frame.
"""
import json
import sys
import time

import cv2
import numpy as np
import torch
import torch.nn as nn
import torch.nn.functional as F
import torchvision

IMAGENET_MEAN = torch.tensor([0.485, 0.456, 0.406]).view(1, 3, 1, 1)
IMAGENET_STD = torch.tensor([0.229, 0.224, 0.225]).view(1, 3, 1, 1)


def block(cin, cout):
    return nn.Sequential(nn.Conv2d(cin, cout, 3, padding=1), nn.ReLU(inplace=True), nn.BatchNorm2d(cout),
                         nn.MaxPool2d(2))


class DepthNet(nn.Module):
    def __init__(self, h=96, w=128):
        super().__init__()
        self.features = nn.Sequential(block(3, 32), block(32, 64), block(64, 128), nn.Dropout(0.25))
        self.head = nn.Sequential(nn.Flatten(), nn.Linear(128 * (h // 8) * (w // 8), 32), nn.ReLU(inplace=True),
                                  nn.Dropout(0.5), nn.Linear(32, 1))

    def forward(self, x):
        return self.head(self.features(x))


class ScoopNet(nn.Module):
    def __init__(self):
        super().__init__()
        self.features = torchvision.models.mobilenet_v2(weights=None).features
        self.head = nn.Sequential(nn.AdaptiveAvgPool2d(1), nn.Flatten(), nn.Linear(1280, 128), nn.ReLU(inplace=True),
                                  nn.Dropout(0.2), nn.Linear(128, 1))

    def forward(self, x):
        return torch.sigmoid(self.head(self.features(x)))


def to_tensor(rgb):
    return torch.from_numpy(rgb).permute(2, 0, 1).float().div_(255.0)


def small(rgb, h, w, mean, std):
    x = F.interpolate(to_tensor(rgb)[None], size=(h, w), mode="bilinear", antialias=True, align_corners=False)
    return (x - mean) / std


def main():
    threads, rounds, n_scoop = int(sys.argv[1]), int(sys.argv[2]), int(sys.argv[3])
    files = sys.argv[4:]
    torch.set_num_threads(threads)
    torch.manual_seed(0)
    frames = [cv2.cvtColor(cv2.imread(p, cv2.IMREAD_COLOR), cv2.COLOR_BGR2RGB) for p in files]
    scoop_frames, target_frames = frames[:n_scoop], frames[n_scoop:]
    maskrcnn = torchvision.models.detection.maskrcnn_resnet50_fpn(
        weights=None, weights_backbone=None, num_classes=5, box_detections_per_img=10).eval()
    scoopnet, depthnet = ScoopNet().eval(), DepthNet().eval()
    half = torch.full((1, 3, 1, 1), 0.5)
    quarter = torch.full((1, 3, 1, 1), 0.25)

    def scoop(rgb):
        return float(scoopnet(small(rgb, 224, 224, IMAGENET_MEAN, IMAGENET_STD))[0, 0]) >= 0.5

    def depth(rgb):
        return float(depthnet(small(rgb, 96, 128, half, quarter))[0, 0])

    def target(rgb):
        out = maskrcnn([to_tensor(rgb)])[0]
        return [m[0] >= 0.5 for m in out["masks"][out["scores"] >= 0.5]]

    times = {k: [] for k in ("scoopnet", "targetnet", "depthnet", "wide", "deep")}

    def timed(f, rgb):
        t = time.perf_counter()
        f(rgb)
        return (time.perf_counter() - t) * 1e3

    with torch.inference_mode():
        scoop(frames[0]), depth(frames[0]), target(target_frames[0])  # warm-up
        for _ in range(rounds):
            for rgb in scoop_frames:
                s, d = timed(scoop, rgb), timed(depth, rgb)
                times["scoopnet"].append(s)
                times["depthnet"].append(d)
                times["deep"].append(s + d)
        for rgb in target_frames:
            s, t = timed(scoop, rgb), timed(target, rgb)
            times["targetnet"].append(t)
            times["wide"].append(s + t)
    print(json.dumps({k: [float(np.percentile(v, 50)), float(np.percentile(v, 99))] for k, v in times.items()}))


if __name__ == "__main__":
    main()
