#!/usr/bin/env python3
"""ScoopNet: which scooping primitive suits the food in the bowl (wide or deep).

MobileNetV2 (ImageNet) features -> global average pooling -> dense 128 relu -> dropout -> dense 1 ->
sigmoid = p(deep). BCE loss, Adam, augmentation with rotations, zooms and flips. Trains on the
seed-1 dataset, evaluates on the held-out seed-2 dataset, exports vision/models/scoopnet.onnx,
checks it with onnxruntime and writes vision/models/scoopnet.card.toml.

    .venv-train/bin/python scripts/train/train_scoopnet.py [--n-train 2000 --n-heldout 300 --aug-copies 3 --epochs 10]
"""

from __future__ import annotations

import argparse
import collections
import sys
import time
from pathlib import Path

import numpy as np
import torch
import torch.nn as nn
import torchvision

sys.path.insert(0, str(Path(__file__).resolve().parent))
import common as C  # noqa: E402

NAME = "scoopnet"
W = H = 224
DROPOUT = 0.2


class ScoopNet(nn.Module):
    def __init__(self, trainable_from: int):
        super().__init__()
        mb = torchvision.models.mobilenet_v2()
        if C.WEIGHTS.exists():
            mb.load_state_dict(torch.load(C.WEIGHTS, map_location="cpu"))
        else:
            sys.exit(f"missing {C.WEIGHTS}: run scripts/train/setup")
        self.frozen = mb.features[:trainable_from]
        self.tuned = mb.features[trainable_from:]
        for p in self.frozen.parameters():
            p.requires_grad_(False)
        self.head = nn.Sequential(
            nn.AdaptiveAvgPool2d(1), nn.Flatten(), nn.Linear(1280, 128), nn.ReLU(inplace=True),
            nn.Dropout(DROPOUT), nn.Linear(128, 1))

    def train(self, mode: bool = True):
        super().train(mode)
        self.frozen.eval()  # frozen batch-norm statistics
        return self

    def logits(self, x):
        if self.training:
            with torch.no_grad():
                f = self.frozen(x)
        else:
            f = self.frozen(x)
        return self.head(self.tuned(f))


class Exported(nn.Module):
    def __init__(self, net: ScoopNet):
        super().__init__()
        self.net = net

    def forward(self, image):
        return torch.sigmoid(self.net.logits(image))


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--n-train", type=int, default=2000)
    ap.add_argument("--n-heldout", type=int, default=300)
    ap.add_argument("--epochs", type=int, default=10, help="passes over the cached augmented features")
    ap.add_argument("--aug-copies", type=int, default=3, help="augmented copies of each training image")
    ap.add_argument("--batch", type=int, default=32)
    ap.add_argument("--lr", type=float, default=1e-3)
    ap.add_argument("--trainable-from", type=int, default=14,
                    help="MobileNetV2 feature blocks from this index on are fine-tuned (0..18); earlier ones frozen")
    ap.add_argument("--threads", type=int, default=2)
    ap.add_argument("--seed", type=int, default=0, help="torch/numpy seed of the training run")
    ap.add_argument("--out", type=Path, default=C.MODELS)
    args = ap.parse_args()

    C.set_threads(args.threads)
    torch.manual_seed(args.seed)
    rng = np.random.default_rng(args.seed)

    dtrain = C.ensure_dataset(NAME, args.n_train, C.TRAIN_SEED)
    dheld = C.ensure_dataset(NAME, args.n_heldout, C.HELDOUT_SEED)
    train_rows = C.read_labels_csv(dtrain, args.n_train)
    held_rows = C.read_labels_csv(dheld, args.n_heldout)
    for nm, rows in (("train", train_rows), ("heldout", held_rows)):
        bal = collections.Counter(r["primitive"] for r in rows)
        kinds = collections.Counter((r["kind"], r["primitive"]) for r in rows)
        C.log(f"{nm}: {len(rows)} images, primitives {dict(bal)}, (kind, primitive) {dict(sorted(kinds.items()))}")

    mean, std = C.IMAGENET_MEAN, C.IMAGENET_STD
    C.log("loading images")
    train_rgb = [C.load_rgb(r["path"]) for r in train_rows]
    y_train = np.array([r["primitive"] == "deep" for r in train_rows], np.float32)
    x_held = np.stack([C.preprocess_path(r["path"], W, H, C.SCALE_U8, mean, std)[0] for r in held_rows])
    y_held = np.array([r["primitive"] == "deep" for r in held_rows], np.float32)

    net = ScoopNet(args.trainable_from)
    params = [p for p in net.parameters() if p.requires_grad]
    C.log(f"parameters: {sum(p.numel() for p in net.parameters()) / 1e6:.2f} M, "
          f"trained {sum(p.numel() for p in params) / 1e6:.2f} M")
    opt = torch.optim.Adam(params, lr=args.lr)
    steps_per_epoch = (len(train_rows) + args.batch - 1) // args.batch
    sched = torch.optim.lr_scheduler.OneCycleLR(opt, max_lr=args.lr, total_steps=args.epochs * steps_per_epoch,
                                                pct_start=0.15)
    # class balance: weight the positive class so both primitives count equally
    pos = float(y_train.mean())
    pos_weight = torch.tensor([(1 - pos) / max(pos, 1e-6)])
    loss_fn = nn.BCEWithLogitsLoss(pos_weight=pos_weight)

    held_frozen = None  # frozen-block features of the held-out images, computed once

    def evaluate() -> tuple[float, np.ndarray]:
        nonlocal held_frozen
        net.eval()
        with torch.no_grad():
            if held_frozen is None:
                held_frozen = torch.cat([net.frozen(torch.from_numpy(x_held[i:i + 64]))
                                         for i in range(0, len(x_held), 64)])
            p = torch.sigmoid(net.head(net.tuned(held_frozen))).numpy()[:, 0]
        return float(((p >= 0.5) == (y_held > 0.5)).mean()), p

    # The frozen blocks dominate the cost on CPU: run them once per augmented copy of each training
    # image (--aug-copies fresh random augmentations), cache their output, then train the tuned
    # blocks and the head over the cache; each epoch draws one of the copies of every image.
    t0 = time.time()
    net.eval()
    cache = []
    with torch.no_grad():
        for k in range(args.aug_copies):
            tk = time.time()
            feats = []
            for b in range(0, len(train_rgb), 64):
                xs = []
                for img in train_rgb[b:b + 64]:
                    m = C.random_affine(rng, max_rot_deg=180.0, zoom=(0.85, 1.2), flip=True, shift_frac=0.04)
                    xs.append(C.preprocess_rgb(C.colour_jitter(rng, C.warp(img, m)), W, H, C.SCALE_U8, mean, std))
                feats.append(net.frozen(torch.from_numpy(np.stack(xs))))
            cache.append(torch.cat(feats))
            C.log(f"augmented copy {k + 1}/{args.aug_copies}: frozen features {tuple(cache[-1].shape)} "
                  f"({time.time() - tk:.0f} s)")
    cache = torch.stack(cache)  # [K, N, C, h, w]
    cache_s = time.time() - t0
    for epoch in range(args.epochs):
        net.train()
        order = rng.permutation(len(train_rows))
        copy = rng.integers(0, args.aug_copies, len(train_rows))
        tot, correct, seen = 0.0, 0, 0
        te = time.time()
        for b in range(0, len(order), args.batch):
            idx = order[b:b + args.batch]
            f = cache[torch.from_numpy(copy[idx]), torch.from_numpy(idx)]
            y = torch.from_numpy(y_train[idx])[:, None]
            logit = net.head(net.tuned(f))
            loss = loss_fn(logit, y)
            opt.zero_grad()
            loss.backward()
            opt.step()
            sched.step()
            tot += loss.item() * len(idx)
            correct += int(((logit.detach() >= 0) == (y > 0.5)).sum())
            seen += len(idx)
        acc, _ = evaluate()
        C.log(f"epoch {epoch + 1}/{args.epochs}: loss {tot / seen:.4f}, train acc {correct / seen:.4f}, "
              f"heldout acc {acc:.4f} ({time.time() - te:.0f} s)")
    train_s = time.time() - t0
    C.log(f"training {train_s:.0f} s")

    acc, p_torch = evaluate()
    per_kind = collections.defaultdict(list)
    for r, p, y in zip(held_rows, p_torch, y_held):
        per_kind[r["kind"]].append((p >= 0.5) == (y > 0.5))
    per_kind_acc = {k: float(np.mean(v)) for k, v in sorted(per_kind.items())}
    wrong = [(r["file"], r["kind"], r["primitive"], float(p)) for r, p, y in zip(held_rows, p_torch, y_held)
             if (p >= 0.5) != (y > 0.5)]
    C.log(f"heldout accuracy {acc:.4f}, per kind {per_kind_acc}")
    if wrong:
        C.log(f"misclassified: {wrong}")

    # ---- export
    args.out.mkdir(parents=True, exist_ok=True)
    onnx_path = args.out / f"{NAME}.onnx"
    model = Exported(net).eval()
    torch.onnx.export(model, (torch.from_numpy(x_held[:1]),), str(onnx_path), dynamo=False, opset_version=17,
                      input_names=["image"], output_names=["p_deep"])
    mb = C.onnx_file_checks(onnx_path)

    # ---- onnxruntime vs torch, on the card's preprocessing from the image files
    sess = C.ort_session(onnx_path)
    diffs, p_ort = [], []
    with torch.no_grad():
        for r, x in zip(held_rows, x_held):
            xin = C.preprocess_path(r["path"], W, H, C.SCALE_U8, mean, std)
            assert np.array_equal(xin[0], x)
            (o,) = sess.run(["p_deep"], {"image": xin})
            t = model(torch.from_numpy(xin)).numpy()
            diffs.append(float(np.abs(o - t).max()))
            p_ort.append(float(o[0, 0]))
    max_abs = max(diffs)
    acc_ort = float(((np.array(p_ort) >= 0.5) == (y_held > 0.5)).mean())
    C.log(f"onnxruntime vs torch: max abs {max_abs:.3g}; onnxruntime heldout accuracy {acc_ort:.4f}")

    C.write_card(
        args.out / f"{NAME}.card.toml",
        top=dict(name=NAME, onnx=onnx_path.name, onnx_sha256=C.sha256(onnx_path), opset=17,
                 architecture=f"MobileNetV2 (ImageNet) -> global average pooling -> dense 128 relu -> "
                              f"dropout {DROPOUT} -> dense 1 -> sigmoid"),
        input_=dict(name="image", shape=[1, 3, H, W], layout="NCHW", colour="RGB", resize="area",
                    scale=C.SCALE_U8, mean=mean, std=std),
        outputs=[dict(name="p_deep", shape=[1, 1],
                      meaning="probability that the food takes the deep primitive (direct scoop); wide below 0.5")],
        decode=dict(threshold=0.5),
        training=dict(
            dataset=C.dataset_command(NAME, args.n_train, C.TRAIN_SEED),
            heldout=C.dataset_command(NAME, args.n_heldout, C.HELDOUT_SEED),
            command=f"{C.PYTHON_CMD} scripts/train/train_{NAME}.py",
            epochs=args.epochs, time_s=round(train_s, 1), machine=C.machine(),
            onnx_vs_torch_max_abs=float(f"{max_abs:.3g}"),
            aug_copies=args.aug_copies, frozen_feature_cache_s=round(cache_s, 1),
            batch=args.batch, optimizer=f"Adam, one-cycle lr max {args.lr}", loss="BCE (positive class weighted to balance)",
            frozen=f"MobileNetV2 features[0:{args.trainable_from}] frozen (batch-norm statistics too)",
            augmentation="rotation +-180 deg about the frame centre, zoom 0.85-1.2, horizontal flip, shift +-4 %, "
                         "brightness/contrast +-8 %; on the 640x480 frame before preprocessing; aug_copies random "
                         "augmentations of each image, their frozen-backbone features cached",
            onnx_mb=round(mb, 2)),
        metrics=dict(accuracy=round(acc, 4), accuracy_onnx=round(acc_ort, 4), heldout_n=len(held_rows),
                     misclassified=len(wrong), target_accuracy=0.99, target_met=bool(acc >= 0.99),
                     misclassified_files=[f for f, *_ in wrong],
                     note="primitive is a function of kind (soup_tofu/tofu/fruit/jelly wide; water/yogurt/cereal "
                          "deep); errors seen here are soup_tofu vs water frames in which the tofu is hidden under "
                          "the soup particles or behind the occluder, or the occluder covers the whole bowl",
                     **{f"accuracy_{k}": round(v, 4) for k, v in per_kind_acc.items()}),
    )


if __name__ == "__main__":
    main()
