#!/usr/bin/env python3
"""TargetNet: instance segmentation of the bowl and the food chunks (tofu, fruit) in the bowl.

torchvision Mask R-CNN on a light ImageNet backbone: MobileNetV2 features (FrozenBatchNorm2d, early
blocks frozen), an FPN on features 6/13/18 (32/96/1280 channels, strides 8/16/32, out_channels 128,
plus a max-pool level), anchors 16-128 px, MultiScaleRoIAlign on the three FPN levels, box head
128*7*7 -> 256 (TwoMLPHead), mask head 4 x 128 channels, 4 classes (background, bowl, tofu, fruit).
The 640x480 frame is resized (INTER_AREA) to 320x320, which the model does not resize again
(min_size = max_size = 320). COCO boxes and masks are scaled from 640x480 to 320x320; jelly
annotations are dropped (jelly is background for this network).

Trains on the seed-1 dataset, evaluates on the held-out seed-2 dataset, exports
vision/models/targetnet.onnx (one input [1,3,320,320] RGB in 0..1; outputs boxes x1,y1,x2,y2 in
input pixels, labels int64, scores, masks [n,1,320,320] probabilities), checks it with
onnxruntime and writes vision/models/targetnet.card.toml.

    .venv-train/bin/python scripts/train/train_targetnet.py [--n-train 600 --n-heldout 150 --epochs 8]
"""

from __future__ import annotations

import argparse
import collections
import json
import math
import sys
import time
from pathlib import Path

import cv2
import numpy as np
import torch
import torch.nn as nn
import torchvision
from torchvision.models.detection import MaskRCNN
from torchvision.models.detection.anchor_utils import AnchorGenerator
from torchvision.models.detection.backbone_utils import BackboneWithFPN
from torchvision.models.detection.faster_rcnn import FastRCNNPredictor, TwoMLPHead
from torchvision.models.detection.mask_rcnn import MaskRCNNHeads, MaskRCNNPredictor
from torchvision.ops import MultiScaleRoIAlign, misc as misc_nn_ops

sys.path.insert(0, str(Path(__file__).resolve().parent))
import common as C  # noqa: E402

NAME = "targetnet"
S = 320  # input W = H
CLASSES = ["background", "bowl", "tofu", "fruit"]
CHUNK = (2, 3)
MEAN0 = [0.0, 0.0, 0.0]
STD1 = [1.0, 1.0, 1.0]
SCORE_T = 0.5
MASK_T = 0.5
MIN_TRAIN_PX = 6  # instances whose 320x320 mask keeps fewer pixels are dropped from the targets
MIN_EVAL_AREA = 50  # chunk instances counted by the detection rate: COCO area >= 50 px of the 640x480 frame


# ---------------------------------------------------------------- model


def build_model(trainable_from: int) -> MaskRCNN:
    mb = torchvision.models.mobilenet_v2(norm_layer=misc_nn_ops.FrozenBatchNorm2d)
    if not C.WEIGHTS.exists():
        sys.exit(f"missing {C.WEIGHTS}: run scripts/train/setup")
    mb.load_state_dict(torch.load(C.WEIGHTS, map_location="cpu"))
    features = mb.features
    for i, layer in enumerate(features):
        for p in layer.parameters():
            p.requires_grad_(i >= trainable_from)
    backbone = BackboneWithFPN(features, return_layers={"6": "0", "13": "1", "18": "2"},
                               in_channels_list=[32, 96, 1280], out_channels=128)
    anchors = AnchorGenerator(sizes=((16,), (32,), (64,), (128,)), aspect_ratios=((0.5, 1.0, 2.0),) * 4)
    box_roi_pool = MultiScaleRoIAlign(featmap_names=["0", "1", "2"], output_size=7, sampling_ratio=2)
    mask_roi_pool = MultiScaleRoIAlign(featmap_names=["0", "1", "2"], output_size=14, sampling_ratio=2)
    model = MaskRCNN(
        backbone, num_classes=None, min_size=S, max_size=S,
        image_mean=C.IMAGENET_MEAN, image_std=C.IMAGENET_STD,
        rpn_anchor_generator=anchors,
        rpn_pre_nms_top_n_train=1000, rpn_post_nms_top_n_train=500,
        rpn_pre_nms_top_n_test=500, rpn_post_nms_top_n_test=300,
        box_roi_pool=box_roi_pool, box_head=TwoMLPHead(128 * 7 * 7, 256),
        box_predictor=FastRCNNPredictor(256, len(CLASSES)),
        box_batch_size_per_image=256, box_detections_per_img=100,
        mask_roi_pool=mask_roi_pool, mask_head=MaskRCNNHeads(128, (128, 128, 128, 128), 1),
        mask_predictor=MaskRCNNPredictor(128, 128, len(CLASSES)),
    )
    return model


class Exported(nn.Module):
    """One tensor in ([1,3,320,320], RGB 0..1), four tensors out."""

    def __init__(self, model: MaskRCNN):
        super().__init__()
        self.model = model

    def forward(self, image):
        out = self.model([image[0]])[0]
        return out["boxes"], out["labels"], out["scores"], out["masks"]


# ---------------------------------------------------------------- data


def decode_rle(seg: dict) -> np.ndarray:
    """Uncompressed COCO RLE (column-major counts, starting with zeros) -> uint8 [h, w]."""
    h, w = seg["size"]
    counts = np.asarray(seg["counts"], np.int64)
    vals = (np.arange(len(counts)) % 2).astype(np.uint8)
    flat = np.repeat(vals, counts)
    if flat.size != h * w:
        raise ValueError(f"RLE covers {flat.size} pixels, not {h * w}")
    return flat.reshape(w, h).T


def load_coco(d: Path, n: int) -> list[dict]:
    coco = json.loads((d / "annotations.json").read_text())
    cat = {c["id"]: c["name"] for c in coco["categories"]}
    label_of = {cid: CLASSES.index(nm) for cid, nm in cat.items() if nm in CLASSES}
    images = sorted(coco["images"], key=lambda im: im["file_name"])[:n]
    by_img = collections.defaultdict(list)
    for a in coco["annotations"]:
        by_img[a["image_id"]].append(a)
    out = []
    for im in images:
        anns = [a for a in by_img[im["id"]] if a["category_id"] in label_of and not a.get("iscrowd", 0)]
        out.append(dict(path=str(d / im["file_name"]), file=im["file_name"], w=im["width"], h=im["height"],
                        anns=[dict(label=label_of[a["category_id"]], seg=a["segmentation"], bbox=a["bbox"],
                                   area=a["area"]) for a in anns],
                        n_jelly=sum(1 for a in by_img[im["id"]] if cat[a["category_id"]] == "jelly")))
    return out


def masks_to_320(masks640: list[np.ndarray]) -> np.ndarray:
    """[h,w] 0/1 masks at 640x480 -> bool [n, 320, 320] by area resize and 0.5 threshold."""
    if not masks640:
        return np.zeros((0, S, S), bool)
    return np.stack([cv2.resize(m.astype(np.float32), (S, S), interpolation=cv2.INTER_AREA) >= 0.5
                     for m in masks640])


def boxes_from_masks(masks: np.ndarray) -> np.ndarray:
    boxes = np.zeros((len(masks), 4), np.float32)
    for i, m in enumerate(masks):
        ys, xs = np.nonzero(m)
        boxes[i] = [xs.min(), ys.min(), xs.max() + 1, ys.max() + 1]
    return boxes


def make_target(rgb640: np.ndarray, sample: dict, rng: np.random.Generator | None):
    """(image tensor [3,320,320] 0..1, target dict) with optional augmentation at 640x480; the target
    also carries the COCO areas (640x480 pixels) of the kept instances under "area640"."""
    masks = [decode_rle(a["seg"]) for a in sample["anns"]]
    labels = [a["label"] for a in sample["anns"]]
    areas = [float(a["area"]) for a in sample["anns"]]
    img = rgb640
    if rng is not None:
        m = C.random_affine(rng, max_rot_deg=180.0, zoom=(0.9, 1.1), flip=True, shift_frac=0.03)
        img = cv2.warpAffine(img, m, (img.shape[1], img.shape[0]), flags=cv2.INTER_LINEAR,
                             borderMode=cv2.BORDER_REPLICATE)
        img = C.colour_jitter(rng, img, 0.06)
        masks = [cv2.warpAffine(k, m, (k.shape[1], k.shape[0]), flags=cv2.INTER_NEAREST,
                                borderMode=cv2.BORDER_CONSTANT, borderValue=0) for k in masks]
    x = C.preprocess_rgb(img, S, S, C.SCALE_U8, MEAN0, STD1)
    m320 = masks_to_320(masks)
    keep = [i for i in range(len(m320)) if m320[i].sum() >= MIN_TRAIN_PX]
    m320 = m320[keep]
    labels = np.asarray([labels[i] for i in keep], np.int64)
    areas = np.asarray([areas[i] for i in keep], np.float32)
    boxes = boxes_from_masks(m320)
    if len(boxes):
        ok = (boxes[:, 2] - boxes[:, 0] >= 1) & (boxes[:, 3] - boxes[:, 1] >= 1)
        m320, labels, boxes, areas = m320[ok], labels[ok], boxes[ok], areas[ok]
    target = dict(boxes=torch.from_numpy(boxes.reshape(-1, 4)), labels=torch.from_numpy(labels),
                  masks=torch.from_numpy(m320.astype(np.uint8)), area640=areas)
    return torch.from_numpy(x), target


# ---------------------------------------------------------------- evaluation


def mask_iou(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """IoU matrix of bool masks a [n,H,W], b [m,H,W]."""
    if len(a) == 0 or len(b) == 0:
        return np.zeros((len(a), len(b)))
    af = a.reshape(len(a), -1).astype(np.float32)
    bf = b.reshape(len(b), -1).astype(np.float32)
    inter = af @ bf.T
    union = af.sum(1)[:, None] + bf.sum(1)[None] - inter
    return inter / np.maximum(union, 1)


def box_iou(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    return torchvision.ops.box_iou(torch.as_tensor(a, dtype=torch.float32).reshape(-1, 4),
                                   torch.as_tensor(b, dtype=torch.float32).reshape(-1, 4)).numpy()


def evaluate(preds: list[tuple], gts: list[dict]) -> dict:
    """preds: per image (boxes, labels, scores, masks [n,1,S,S] probabilities); gts: per image
    dict(labels, masks bool [n,S,S], n_jelly). IoU at 320x320 (the network's input resolution)."""
    n_chunks = det = det_same_class = n_all = det_all = n_small = 0
    matched_ious, bowl_ious, fp_chunks, chunk_preds = [], [], 0, 0
    per_class = collections.Counter()
    per_class_det = collections.Counter()
    jelly_imgs = jelly_fp = 0
    for (boxes, labels, scores, masks), gt in zip(preds, gts):
        keep = scores >= SCORE_T
        pl, pm = labels[keep], masks[keep][:, 0] >= MASK_T
        chunk_sel = np.isin(pl, CHUNK)
        pcm, pcl = pm[chunk_sel], pl[chunk_sel]
        gl, gm = gt["labels"], gt["masks"]
        gchunk = np.isin(gl, CHUNK)
        iou = mask_iou(gm[gchunk], pcm)
        n_all += int(gchunk.sum()) + gt["n_tiny_dropped"]
        for j, (lab, area) in enumerate(zip(gl[gchunk], gt["area640"][gchunk])):
            hit = bool(iou.shape[1] and iou[j].max() >= 0.5)
            det_all += hit
            if area < MIN_EVAL_AREA:
                n_small += 1
                continue
            n_chunks += 1
            per_class[int(lab)] += 1
            if hit:
                det += 1
                per_class_det[int(lab)] += 1
                matched_ious.append(float(iou[j].max()))
                if (iou[j] >= 0.5)[pcl == lab].any():
                    det_same_class += 1
        chunk_preds += len(pcm)
        if iou.shape[1]:
            fp_chunks += int((iou.max(0) < 0.5).sum()) if iou.shape[0] else len(pcm)
        else:
            fp_chunks += 0
        if gt["n_jelly"] > 0:
            jelly_imgs += 1
            jelly_fp += len(pcm) if not gchunk.any() else 0
        # bowl: the highest-scoring bowl prediction (any score), IoU 0 where none
        gb = gm[gl == 1]
        bsel = np.nonzero(labels == 1)[0]
        if len(gb):
            if len(bsel):
                b = bsel[np.argmax(scores[bsel])]
                bowl_ious.append(float(mask_iou(gb[:1], (masks[b:b + 1, 0] >= MASK_T))[0, 0]))
            else:
                bowl_ious.append(0.0)
    return dict(
        chunk_detection_rate=det / max(n_chunks, 1),
        chunk_detection_rate_same_class=det_same_class / max(n_chunks, 1),
        chunk_mask_iou_matched=float(np.mean(matched_ious)) if matched_ious else 0.0,
        bowl_mask_iou=float(np.mean(bowl_ious)) if bowl_ious else 0.0,
        bowl_mask_iou_min=float(np.min(bowl_ious)) if bowl_ious else 0.0,
        chunk_precision=(chunk_preds - fp_chunks) / max(chunk_preds, 1),
        gt_chunks=n_chunks,
        gt_chunks_below_min_area=n_small,
        chunk_detection_rate_all_instances=det_all / max(n_all, 1),
        gt_chunks_all=n_all,
        tofu_detection_rate=per_class_det[2] / max(per_class[2], 1),
        fruit_detection_rate=per_class_det[3] / max(per_class[3], 1),
        jelly_images=jelly_imgs, chunk_predictions_on_jelly_images=jelly_fp,
    )


def to_np(out: dict | tuple) -> tuple:
    if isinstance(out, dict):
        out = (out["boxes"], out["labels"], out["scores"], out["masks"])
    return tuple(np.asarray(t.detach().numpy() if torch.is_tensor(t) else t) for t in out)


# ---------------------------------------------------------------- main


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--n-train", type=int, default=600)
    ap.add_argument("--n-heldout", type=int, default=150)
    ap.add_argument("--epochs", type=float, default=8, help="passes over the training set (fractions allowed)")
    ap.add_argument("--batch", type=int, default=2)
    ap.add_argument("--lr", type=float, default=0.01)
    ap.add_argument("--warmup", type=int, default=200, help="linear warm-up iterations")
    ap.add_argument("--clip", type=float, default=5.0, help="gradient norm clip")
    ap.add_argument("--trainable-from", type=int, default=7,
                    help="MobileNetV2 feature blocks from this index on are trained; earlier ones frozen")
    ap.add_argument("--threads", type=int, default=2)
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--budget-min", type=float, default=None,
                    help="cap the training wall time: the iteration count follows the measured speed to fit (never above --epochs)")
    ap.add_argument("--init", type=Path, default=None,
                    help="fine-tune: start training from this state dict instead of ImageNet")
    ap.add_argument("--load", type=Path, default=None,
                    help="skip training: load this state dict (the script saves out/checkpoints/targetnet.pt)")
    ap.add_argument("--out", type=Path, default=C.MODELS)
    args = ap.parse_args()

    C.set_threads(args.threads)
    torch.manual_seed(args.seed)
    rng = np.random.default_rng(args.seed)

    dtrain = C.ensure_dataset(NAME, args.n_train, C.TRAIN_SEED)
    dheld = C.ensure_dataset(NAME, args.n_heldout, C.HELDOUT_SEED)
    train = load_coco(dtrain, args.n_train)
    held = load_coco(dheld, args.n_heldout)
    for nm, ds in (("train", train), ("heldout", held)):
        cnt = collections.Counter(CLASSES[a["label"]] for s in ds for a in s["anns"])
        C.log(f"{nm}: {len(ds)} images, instances {dict(cnt)}, jelly annotations dropped "
              f"{sum(s['n_jelly'] for s in ds)} (in {sum(1 for s in ds if s['n_jelly'])} images)")

    C.log("loading images")
    train_rgb = [C.load_rgb(s["path"]) for s in train]
    held_x, held_gt = [], []
    for s in held:
        x, t = make_target(C.load_rgb(s["path"]), s, None)
        assert np.array_equal(x.numpy(), C.preprocess_path(s["path"], S, S, C.SCALE_U8, MEAN0, STD1)[0])
        held_x.append(x)
        held_gt.append(dict(labels=t["labels"].numpy(), masks=t["masks"].numpy().astype(bool), n_jelly=s["n_jelly"],
                            area640=t["area640"], n_tiny_dropped=sum(
                                1 for a in s["anns"] if a["label"] in CHUNK) - int(np.isin(t["labels"].numpy(), CHUNK).sum())))

    model = build_model(args.trainable_from)
    params = [p for p in model.parameters() if p.requires_grad]
    n_all = sum(p.numel() for p in model.parameters()) + sum(b.numel() for b in model.buffers())
    C.log(f"parameters (incl. frozen batch-norm buffers): {n_all / 1e6:.2f} M, trained "
          f"{sum(p.numel() for p in params) / 1e6:.2f} M")
    opt = torch.optim.SGD(params, lr=args.lr, momentum=0.9, weight_decay=1e-4)
    iters_per_epoch = math.ceil(len(train) / args.batch)
    total = int(round(args.epochs * iters_per_epoch))

    def lr_at(it: int) -> float:
        if it < args.warmup:
            return args.lr * (0.05 + 0.95 * it / args.warmup)
        p = (it - args.warmup) / max(total - args.warmup, 1)
        return args.lr * (0.02 + 0.98 * 0.5 * (1 + math.cos(math.pi * p)))

    def predict_all() -> list[tuple]:
        model.eval()
        with torch.no_grad():
            return [to_np(model([x])[0]) for x in held_x]

    C.log(f"training {total} iterations of batch {args.batch} ({args.epochs} epochs)")
    t0 = time.time()
    it = 0
    if args.init is not None:
        model.load_state_dict(torch.load(args.init, map_location="cpu"))
        C.log(f"fine-tuning from {args.init}")
    if args.load is not None:
        model.load_state_dict(torch.load(args.load, map_location="cpu"))
        meta = json.loads(Path(str(args.load) + ".json").read_text())
        C.log(f"loaded {args.load} ({meta}); training skipped")
        total = 0
    run = collections.defaultdict(float)
    probe = collections.defaultdict(list)
    last_best = nthr = args.threads
    probe_done = False
    dts: list[float] = []
    total0 = total
    nrun = 0
    while it < total:
        order = rng.permutation(len(train))
        for b in range(0, len(order) - args.batch + 1, args.batch):
            if it >= total:
                break
            model.train()
            imgs, tgts = [], []
            for i in order[b:b + args.batch]:
                x, t = make_target(train_rgb[i], train[i], rng)
                t.pop("area640")
                imgs.append(x)
                tgts.append(t)
            # Thread count: where another process shares the 2 vCPUs, 1 thread beats 2 by far
            # (spinning OpenMP workers); every 200 iterations, 4 iterations on each count pick the faster.
            probing = args.threads > 1 and it % 200 < 8 and not probe_done
            if probing:
                nthr = 1 if it % 200 < 4 else args.threads
                torch.set_num_threads(nthr)
            for g in opt.param_groups:
                g["lr"] = lr_at(it)
            ti = time.time()
            losses = model(imgs, tgts)
            loss = sum(losses.values())
            if not torch.isfinite(loss):
                C.log(f"iteration {it}: non-finite loss {({k: float(v) for k, v in losses.items()})}, skipped")
                opt.zero_grad()
                it += 1
                continue
            opt.zero_grad()
            loss.backward()
            torch.nn.utils.clip_grad_norm_(params, args.clip)
            opt.step()
            dts.append(time.time() - ti)
            if probing:
                probe[nthr].append(dts[-1])
                t1m = float(np.median(probe[1][1:] or probe[1]))
                if it % 200 == 7 or (nthr > 1 and dts[-1] > 3 * t1m):
                    t2m = float(np.median(probe[args.threads][1:] or probe[args.threads]))
                    best = 1 if t1m < t2m else args.threads
                    torch.set_num_threads(best)
                    if it < 8 or best != last_best:
                        C.log(f"it {it}: {t1m:.2f} s/it on 1 thread, {t2m:.2f} on {args.threads}: using {best}")
                    last_best = best
                    probe.clear()
                    probe_done = True
            if it % 200 == 199:
                probe_done = False
            if args.budget_min is not None and it >= 30 and it % 10 == 0:
                rate = float(np.median(dts[-30:]))
                fit = it + int((args.budget_min * 60 - (time.time() - t0)) / rate)
                new_total = max(min(total0, fit), args.warmup + 50)
                if abs(new_total - total) > 20:
                    C.log(f"it {it}: --budget-min {args.budget_min} at {rate:.2f} s/it: {total} -> {new_total} "
                          f"iterations ({new_total / iters_per_epoch:.2f} epochs)")
                    total = new_total
            for k, v in losses.items():
                run[k] += float(v.detach())
            run["total"] += loss.item()
            nrun += 1
            it += 1
            if it % 50 == 0 or it == total or it in (5, 20):
                el = time.time() - t0
                C.log(f"it {it}/{total} lr {lr_at(it - 1):.4f} " + " ".join(f"{k.replace('loss_', '')} {v / nrun:.3f}"
                      for k, v in run.items()) + f" ({el / it:.2f} s/it, eta {el / it * (total - it) / 60:.1f} min)")
                run.clear()
                nrun = 0
    train_s = time.time() - t0
    C.log(f"training {train_s:.0f} s")
    if args.load is None:
        ck = C.ROOT / "out" / "checkpoints" / f"{NAME}.pt"
        ck.parent.mkdir(parents=True, exist_ok=True)
        torch.save(model.state_dict(), ck)
        Path(str(ck) + ".json").write_text(json.dumps(dict(iterations=total, train_s=train_s)))
        C.log(f"saved {ck}")
    else:
        total, train_s = meta["iterations"], meta["train_s"]
    epochs_done = total / iters_per_epoch

    t1 = time.time()
    preds = predict_all()
    eval_s = time.time() - t1
    m = evaluate(preds, held_gt)
    C.log(f"heldout (torch, {eval_s / len(held_x):.2f} s/image): {m}")

    # ---- export
    args.out.mkdir(parents=True, exist_ok=True)
    onnx_path = args.out / f"{NAME}.onnx"
    exp = Exported(model).eval()
    names = ["boxes", "labels", "scores", "masks"]
    torch.onnx.export(exp, (held_x[0][None],), str(onnx_path), dynamo=False, opset_version=17,
                      input_names=["image"], output_names=names,
                      dynamic_axes={k: {0: "n"} for k in names})
    mb = C.onnx_file_checks(onnx_path)

    # ---- onnxruntime vs torch, from the image files through the card's preprocessing
    sess = C.ort_session(onnx_path)
    ort_preds = []
    d_box = d_score = d_mask = 0.0
    unmatched = 0
    n_cmp = 0
    t1 = time.time()
    for s, tp in zip(held, preds):
        xin = C.preprocess_path(s["path"], S, S, C.SCALE_U8, MEAN0, STD1)
        o = sess.run(names, {"image": xin})
        o = (o[0], o[1].astype(np.int64), o[2], o[3])
        ort_preds.append(o)
        # match the torch detections with score >= 0.05 to onnxruntime ones of the same label by box IoU
        tb, tl, ts, tm = tp
        ob, ol, os_, om = o
        for k in np.nonzero(ts >= 0.05)[0]:
            cand = np.nonzero(ol == tl[k])[0]
            if len(cand) == 0:
                unmatched += int(ts[k] >= SCORE_T)
                continue
            ious = box_iou(tb[k:k + 1], ob[cand])[0]
            j = cand[np.argmax(ious)]
            if ious.max() < 0.9:
                unmatched += int(ts[k] >= SCORE_T)
                continue
            n_cmp += 1
            d_box = max(d_box, float(np.abs(tb[k] - ob[j]).max()))
            d_score = max(d_score, float(abs(ts[k] - os_[j])))
            d_mask = max(d_mask, float(np.abs(tm[k] - om[j]).max()))
    ort_s = (time.time() - t1) / len(held)
    m_ort = evaluate(ort_preds, held_gt)
    C.log(f"onnxruntime vs torch over {n_cmp} matched detections: boxes max abs {d_box:.3g} px, scores {d_score:.3g}, "
          f"masks {d_mask:.3g}; unmatched torch detections with score >= {SCORE_T}: {unmatched}")
    C.log(f"heldout (onnxruntime, {ort_s:.2f} s/image): {m_ort}")

    r4 = lambda v: round(v, 4) if isinstance(v, float) else v  # noqa: E731
    C.write_card(
        args.out / f"{NAME}.card.toml",
        top=dict(name=NAME, onnx=onnx_path.name, onnx_sha256=C.sha256(onnx_path), opset=17,
                 architecture="Mask R-CNN (torchvision): MobileNetV2 (ImageNet, frozen batch norm) features 6/13/18 "
                              "-> FPN 128 channels (+ max-pool level), anchors 16-128 px x ratios 0.5/1/2, "
                              "MultiScaleRoIAlign, box head 128*7*7 -> 256 -> 256 (TwoMLPHead), mask head 4 x 128 "
                              "conv -> 28x28 masks pasted to 320x320; internal normalisation with ImageNet "
                              "mean/std, no internal resize"),
        input_=dict(name="image", shape=[1, 3, S, S], layout="NCHW", colour="RGB", resize="area",
                    scale=C.SCALE_U8, mean=MEAN0, std=STD1),
        outputs=[
            dict(name="boxes", shape=[-1, 4], meaning="x1, y1, x2, y2 in 320x320 input pixels (float32), "
                 "sorted by descending score within the output"),
            dict(name="labels", shape=[-1], meaning="class index (int64) into decode.classes"),
            dict(name="scores", shape=[-1], meaning="detection confidence 0..1 (float32)"),
            dict(name="masks", shape=[-1, 1, S, S], meaning="per-instance mask probability 0..1 at 320x320 "
                 "(the input resolution; scale x by 2 and y by 1.5 for the 640x480 frame)"),
        ],
        decode=dict(classes=CLASSES, score_threshold=SCORE_T, mask_threshold=MASK_T),
        training=dict(
            dataset=C.dataset_command(NAME, args.n_train, C.TRAIN_SEED),
            heldout=C.dataset_command(NAME, args.n_heldout, C.HELDOUT_SEED),
            command=f"{C.PYTHON_CMD} scripts/train/train_{NAME}.py",
            epochs=round(epochs_done, 2) if epochs_done != int(epochs_done) else int(epochs_done),
            time_s=round(train_s, 1), machine=C.machine(),
            onnx_vs_torch_max_abs=float(f"{max(d_box, d_score):.3g}"),
            onnx_vs_torch_boxes_max_abs_px=float(f"{d_box:.3g}"),
            onnx_vs_torch_scores_max_abs=float(f"{d_score:.3g}"),
            onnx_vs_torch_masks_max_abs=float(f"{d_mask:.3g}"),
            onnx_vs_torch_matched_detections=n_cmp, onnx_vs_torch_unmatched=unmatched,
            iterations=total, batch=args.batch,
            optimizer=f"SGD momentum 0.9, weight decay 1e-4, lr {args.lr} with {args.warmup}-iteration linear "
                      f"warm-up then cosine to 2 %, gradient norm clipped at {args.clip}",
            frozen=f"MobileNetV2 features[0:{args.trainable_from}] frozen; all batch norm frozen (FrozenBatchNorm2d)",
            augmentation="rotation +-180 deg about the frame centre, zoom 0.9-1.1, horizontal flip, shift +-3 %, "
                         "brightness/contrast +-6 %; on the 640x480 frame and masks before preprocessing",
            labels="COCO categories bowl, tofu, fruit; jelly annotations dropped; masks area-resized to 320x320 "
                   "and thresholded at 0.5, boxes recomputed from the resized masks",
            onnx_mb=round(mb, 2), onnx_seconds_per_image=round(ort_s, 3)),
        metrics=dict(iou_resolution="320x320 (the network input; ground-truth masks area-resized from 640x480, "
                                    "threshold 0.5)",
                     chunk_detection_counts=f"ground-truth tofu/fruit instances with COCO area >= {MIN_EVAL_AREA} px "
                                            "(640x480 frame); chunk_detection_rate_all_instances counts every one, "
                                            "including slivers of chunks hidden among soup particles",
                     heldout_images=len(held),
                     **{k: r4(v) for k, v in m.items()},
                     target_chunk_detection_rate=0.95, target_met=bool(m["chunk_detection_rate"] >= 0.95),
                     chunk_detection_rate_onnx=r4(m_ort["chunk_detection_rate"]),
                     bowl_mask_iou_onnx=r4(m_ort["bowl_mask_iou"])),
    )


if __name__ == "__main__":
    main()
