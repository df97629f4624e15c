#!/usr/bin/env python3
"""DepthNet: the depth of the food in the bowl (metres), from the wrist camera image.

The paper's network: conv blocks of 32, 64 and 128 filters (3x3, relu), each with batch norm and
2x2 max pooling, dropout 0.25 after the conv stack, flatten, dense 32 relu, dropout 0.5, dense 1
linear. Regresses the food depth h in metres (trained on a standardised target; the exported ONNX
outputs metres). By default h is the depth the bowl was served at (`fill_depth_m`: the paper's
three depth classes, 2, 4 and 5.5 cm); `--target level` (the shipped model) regresses the measured
level `depth_h_m` instead, which sits 4-5.5 mm below the 4 and 5.5 cm fills and, in the part-eaten
bowls of the dataset, follows the food down as a meal does.
Trains on the seed-1 dataset, evaluates on the held-out seed-2 dataset, exports
vision/models/depthnet.onnx, checks it with onnxruntime and writes vision/models/depthnet.card.toml.

    .venv-train/bin/python scripts/train/train_depthnet.py [--n-train 1200 --n-heldout 300 --epochs 15]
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

sys.path.insert(0, str(Path(__file__).resolve().parent))
import common as C  # noqa: E402

NAME = "depthnet"
W, H = 128, 96
BINS = [0.02, 0.04, 0.055]
T_MEAN, T_STD = 0.0375, 0.015  # target standardisation (metres)
LABEL_NOTES = {
    "fill": "h is regressed on fill_depth_m, the depth the bowl was served at (the paper's depth classes); "
            "mae_m is against the measured settled level depth_h_m, which sits 4-5.5 mm below the 4 and 5.5 cm "
            "fills, mae_fill_m against the fill",
    "level": "h is regressed on the measured level depth_h_m (the 95th percentile of the food's tops), which sits "
             "4-5.5 mm below the 4 and 5.5 cm fills; the dataset holds bowls as served and part-eaten ones "
             "(part_eaten = 1: scoops taken out of the top, craters kept as a meal keeps them), so h follows the "
             "level down a meal; the bin metrics (against the fill) count the bowls as served only, and a 5.5 cm "
             "bowl's level (4.95 cm) sits near the 4.75 cm edge of its bin",
}
MEAN = [0.5, 0.5, 0.5]
STD = [0.25, 0.25, 0.25]


def block(cin: int, cout: int) -> nn.Sequential:
    return nn.Sequential(nn.Conv2d(cin, cout, 3, padding=1), nn.ReLU(inplace=True), nn.BatchNorm2d(cout),
                         nn.MaxPool2d(2))


class DepthNet(nn.Module):
    def __init__(self):
        super().__init__()
        self.features = nn.Sequential(block(3, 32), block(32, 64), block(64, 128), nn.Dropout(0.25))
        self.head = nn.Sequential(nn.Flatten(), nn.Linear(128 * (H // 8) * (W // 8), 32), nn.ReLU(inplace=True),
                                  nn.Dropout(0.5), nn.Linear(32, 1))

    def forward(self, x):  # standardised depth
        return self.head(self.features(x))


class Exported(nn.Module):
    def __init__(self, net: DepthNet):
        super().__init__()
        self.net = net

    def forward(self, image):
        return self.net(image) * T_STD + T_MEAN  # metres


def metrics(pred: np.ndarray, rows: list[dict]) -> dict:
    """MAE against the measured level on every image; the bin metrics (against the served fill) on
    the bowls as served only: a part-eaten bowl's fill says nothing about its level."""
    out = metrics_of(pred, rows)
    eaten = np.array([r.get("part_eaten", "0") == "1" for r in rows])
    if eaten.any():
        served = metrics_of(pred[~eaten], [r for r, e in zip(rows, eaten) if not e])
        out.update({k: v for k, v in served.items() if "bin_accuracy" in k})
        out["served_n"] = int((~eaten).sum())
        out["part_eaten_n"] = int(eaten.sum())
        out["mae_m_served"] = served["mae_m"]
        out["mae_m_part_eaten"] = float(np.abs(pred[eaten] - np.array(
            [float(r["depth_h_m"]) for r, e in zip(rows, eaten) if e])).mean())
    return out


def metrics_of(pred: np.ndarray, rows: list[dict]) -> dict:
    depth = np.array([float(r["depth_h_m"]) for r in rows])
    fill = np.array([float(r["fill_depth_m"]) for r in rows])
    ok = np.isclose(C.nearest_bin(pred, BINS), fill, atol=1e-6)
    out = dict(mae_m=float(np.abs(pred - depth).mean()), rmse_m=float(np.sqrt(((pred - depth) ** 2).mean())),
               mae_fill_m=float(np.abs(pred - fill).mean()), bin_accuracy=float(ok.mean()))
    # what a perfect depth_h_m regressor would score on the bin metric (label consistency)
    out["bin_accuracy_of_true_depth"] = float(np.isclose(C.nearest_bin(depth, BINS), fill, atol=1e-6).mean())
    # the predicted bin against the bin of the labelled depth_h_m (what a regressor can be asked for)
    out["bin_accuracy_vs_depth_h_bin"] = float(np.isclose(C.nearest_bin(pred, BINS), C.nearest_bin(depth, BINS)).mean())
    nj = np.array([r["kind"] != "jelly" for r in rows])
    if nj.any():
        out["bin_accuracy_without_jelly"] = float(ok[nj].mean())
    kinds = sorted({r["kind"] for r in rows})
    for k in kinds:
        sel = np.array([r["kind"] == k for r in rows])
        out[f"mae_m_{k}"] = float(np.abs(pred[sel] - depth[sel]).mean())
        out[f"bin_accuracy_{k}"] = float(ok[sel].mean())
    return out


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--n-train", type=int, default=1200)
    ap.add_argument("--n-heldout", type=int, default=300)
    ap.add_argument("--epochs", type=int, default=15)
    ap.add_argument("--batch", type=int, default=32)
    ap.add_argument("--lr", type=float, default=2e-3)
    ap.add_argument("--threads", type=int, default=2)
    ap.add_argument("--seed", type=int, default=0, help="torch/numpy seed of the training run")
    ap.add_argument("--out", type=Path, default=C.MODELS)
    ap.add_argument("--target", choices=["fill", "level"], default="fill",
                    help="regress the served fill depth (default) or the measured level depth_h_m")
    args = ap.parse_args()
    target_col = "fill_depth_m" if args.target == "fill" else "depth_h_m"

    C.set_threads(args.threads)
    torch.manual_seed(args.seed)
    rng = np.random.default_rng(args.seed)

    dtrain = C.ensure_dataset(NAME, args.n_train, C.TRAIN_SEED)
    dheld = C.ensure_dataset(NAME, args.n_heldout, C.HELDOUT_SEED)
    train_rows = C.read_labels_csv(dtrain, args.n_train)
    held_rows = C.read_labels_csv(dheld, args.n_heldout)
    for nm, rows in (("train", train_rows), ("heldout", held_rows)):
        d = np.array([float(r["depth_h_m"]) for r in rows])
        C.log(f"{nm}: {len(rows)} images, depth_h_m {d.min():.4f}..{d.max():.4f} mean {d.mean():.4f}, "
              f"fill {dict(sorted(collections.Counter(r['fill_depth_m'] for r in rows).items()))}, "
              f"kinds {dict(sorted(collections.Counter(r['kind'] for r in rows).items()))}")

    C.log("loading images")
    train_rgb = [C.load_rgb(r["path"]) for r in train_rows]
    y_train = ((np.array([float(r[target_col]) for r in train_rows], np.float32) - T_MEAN) / T_STD)
    x_held = np.stack([C.preprocess_path(r["path"], W, H, C.SCALE_U8, MEAN, STD)[0] for r in held_rows])

    net = DepthNet()
    C.log(f"parameters: {sum(p.numel() for p in net.parameters()) / 1e6:.2f} M")
    opt = torch.optim.Adam(net.parameters(), lr=args.lr, weight_decay=1e-5)
    steps_per_epoch = (len(train_rows) + args.batch - 1) // args.batch
    sched = torch.optim.lr_scheduler.OneCycleLR(opt, max_lr=args.lr, total_steps=args.epochs * steps_per_epoch,
                                                pct_start=0.2)
    loss_fn = nn.SmoothL1Loss(beta=0.5)

    def predict(model=None) -> np.ndarray:
        net.eval()
        with torch.no_grad():
            out = [net(torch.from_numpy(x_held[i:i + 64])).numpy()[:, 0] for i in range(0, len(x_held), 64)]
        return np.concatenate(out) * T_STD + T_MEAN

    t0 = time.time()
    for epoch in range(args.epochs):
        net.train()
        order = rng.permutation(len(train_rows))
        tot, seen = 0.0, 0
        te = time.time()
        for b in range(0, len(order), args.batch):
            idx = order[b:b + args.batch]
            xs = []
            for i in idx:
                # rotations, flips and a small shift; no zoom (the apparent size of the food surface is the cue)
                m = C.random_affine(rng, max_rot_deg=180.0, zoom=(0.97, 1.03), flip=True, shift_frac=0.03)
                img = C.colour_jitter(rng, C.warp(train_rgb[i], m))
                xs.append(C.preprocess_rgb(img, W, H, C.SCALE_U8, MEAN, STD))
            x = torch.from_numpy(np.stack(xs))
            y = torch.from_numpy(y_train[idx])[:, None]
            loss = loss_fn(net(x), y)
            opt.zero_grad()
            loss.backward()
            opt.step()
            sched.step()
            tot += loss.item() * len(idx)
            seen += len(idx)
        m = metrics(predict(), held_rows)
        C.log(f"epoch {epoch + 1}/{args.epochs}: loss {tot / seen:.4f}, heldout MAE {m['mae_m'] * 1000:.2f} mm, "
              f"bin acc {m['bin_accuracy']:.4f} ({time.time() - te:.0f} s)")
    train_s = time.time() - t0
    C.log(f"training {train_s:.0f} s")

    pred = predict()
    m = metrics(pred, held_rows)
    C.log(f"heldout: {m}")
    fill = np.array([float(r["fill_depth_m"]) for r in held_rows])
    wrong = [(r["file"], r["kind"], r["depth_h_m"], r["fill_depth_m"], round(float(p), 4))
             for r, p, f in zip(held_rows, pred, fill)
             if r.get("part_eaten", "0") != "1" and not np.isclose(C.nearest_bin([p], BINS)[0], f)]
    if wrong:
        C.log(f"wrong bin ({len(wrong)}): {wrong[:40]}")

    # ---- export
    args.out.mkdir(parents=True, exist_ok=True)
    onnx_path = args.out / f"{NAME}.onnx"
    model = Exported(net).eval()
    torch.onnx.export(model, (torch.from_numpy(x_held[:1]),), str(onnx_path), dynamo=False, opset_version=17,
                      input_names=["image"], output_names=["depth_h_m"])
    mb = C.onnx_file_checks(onnx_path)

    sess = C.ort_session(onnx_path)
    diffs, p_ort = [], []
    with torch.no_grad():
        for r, x in zip(held_rows, x_held):
            xin = C.preprocess_path(r["path"], W, H, C.SCALE_U8, MEAN, STD)
            assert np.array_equal(xin[0], x)
            (o,) = sess.run(["depth_h_m"], {"image": xin})
            t = model(torch.from_numpy(xin)).numpy()
            diffs.append(float(np.abs(o - t).max()))
            p_ort.append(float(o[0, 0]))
    max_abs = max(diffs)
    m_ort = metrics(np.array(p_ort), held_rows)
    C.log(f"onnxruntime vs torch: max abs {max_abs:.3g} m; onnxruntime MAE {m_ort['mae_m'] * 1000:.2f} mm, "
          f"bin acc {m_ort['bin_accuracy']:.4f}")

    C.write_card(
        args.out / f"{NAME}.card.toml",
        top=dict(name=NAME, onnx=onnx_path.name, onnx_sha256=C.sha256(onnx_path), opset=17,
                 architecture="conv 32 3x3 relu, batch norm, max pool 2 -> conv 64 3x3 relu, batch norm, max pool 2 "
                              "-> conv 128 3x3 relu, batch norm, max pool 2 -> dropout 0.25 -> flatten -> "
                              "dense 32 relu -> dropout 0.5 -> dense 1 linear (metres)"),
        input_=dict(name="image", shape=[1, 3, H, W], layout="NCHW", colour="RGB", resize="area",
                    scale=C.SCALE_U8, mean=MEAN, std=STD),
        outputs=[dict(name="depth_h_m", shape=[1, 1],
                      meaning=f"depth h of the food in the bowl, metres (regressed on {target_col})")],
        decode=dict(unit="m", bins=BINS),
        training=dict(
            dataset=C.dataset_command(NAME, args.n_train, C.TRAIN_SEED),
            heldout=C.dataset_command(NAME, args.n_heldout, C.HELDOUT_SEED),
            command=f"{C.PYTHON_CMD} scripts/train/train_{NAME}.py --target {args.target}",
            epochs=args.epochs, time_s=round(train_s, 1), machine=C.machine(),
            onnx_vs_torch_max_abs=float(f"{max_abs:.3g}"),
            batch=args.batch, optimizer=f"Adam, one-cycle lr max {args.lr}",
            target=target_col,
            loss=f"smooth L1 on ({target_col} - {T_MEAN}) / {T_STD}",
            augmentation="rotation +-180 deg about the frame centre, zoom 0.97-1.03, horizontal flip, shift +-3 %, "
                         "brightness/contrast +-8 %; on the 640x480 frame before preprocessing",
            onnx_mb=round(mb, 2)),
        metrics=dict(heldout_n=len(held_rows), **{k: round(v, 5) for k, v in m.items()},
                     target_bin_accuracy=0.95, target_met=bool(m["bin_accuracy"] >= 0.95), note=LABEL_NOTES[args.target],
                     target_mae_m=0.005, target_mae_met=bool(m["mae_m"] <= 0.005),
                     bin_accuracy_onnx=round(m_ort["bin_accuracy"], 5), mae_m_onnx=round(m_ort["mae_m"], 5)),
    )


if __name__ == "__main__":
    main()
