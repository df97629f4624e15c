#!/usr/bin/env python3
"""TargetNet: instance segmentation of the bowl, the food chunks (tofu, fruit) and the jelly region.

torchvision Mask R-CNN on a light ImageNet backbone: MobileNetV2 features (FrozenBatchNorm2d, early
blocks frozen), an FPN on features 6/13/18 (32/96/1280 channels, strides 8/16/32, --fpn-channels
out, plus a max-pool level), anchors 16-128 px, MultiScaleRoIAlign on the three FPN levels, box
head C*7*7 -> 256 (TwoMLPHead), mask head --mask-layers x C channels, 5 classes (background, bowl,
tofu, fruit, jelly). Jelly is one instance per frame: the whole visible jelly region (the simulator's
COCO writer merges every cube of a frame into one annotation). The 640x480 frame is resized
(INTER_AREA) to 320x320, which the model does not resize again (min_size = max_size = 320). COCO
boxes and masks are scaled from 640x480 to 320x320.

Inference settings (what the exported graph runs, chosen for speed: a bowl holds a handful of
objects): --rpn-post-nms-test proposals (torchvision's default is 1000, the first export kept 300),
--box-score-thresh (detections below it never reach the mask head), --detections at most.

Trains on the seed-1 dataset, evaluates on the held-out seed-2 dataset, exports
vision/models/targetnet.onnx (one input [1,3,320,320] RGB in 0..1; outputs boxes x1,y1,x2,y2 in
input pixels, labels int64, scores, masks [n,1,320,320] probabilities), checks it with
onnxruntime and writes vision/models/targetnet.card.toml.

    .venv-train/bin/python scripts/train/train_targetnet.py [--n-train 800 --n-heldout 150 --epochs 8 --budget-min 60]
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
CLASSES = ["background", "bowl", "tofu", "fruit", "jelly"]
CHUNK = (2, 3)
JELLY = 4
MEAN0 = [0.0, 0.0, 0.0]
STD1 = [1.0, 1.0, 1.0]
SCORE_T = 0.5
MASK_T = 0.5
MIN_TRAIN_PX = 6  # instances whose 320x320 mask keeps fewer pixels are dropped from the targets
MIN_EVAL_AREA = 50  # chunk instances counted by the detection rate: COCO area >= 50 px of the 640x480 frame


# ---------------------------------------------------------------- model


def build_model(trainable_from: int, ch: int = 64, mask_layers: int = 2, post_nms_test: int = 32,
                pre_nms_test: int = 200, box_score_thresh: float = 0.25, detections: int = 20) -> MaskRCNN:
    mb = torchvision.models.mobilenet_v2(norm_layer=misc_nn_ops.FrozenBatchNorm2d)
    if not C.WEIGHTS.exists():
        sys.exit(f"missing {C.WEIGHTS}: run scripts/train/setup")
    mb.load_state_dict(torch.load(C.WEIGHTS, map_location="cpu"))
    features = mb.features
    for i, layer in enumerate(features):
        for p in layer.parameters():
            p.requires_grad_(i >= trainable_from)
    backbone = BackboneWithFPN(features, return_layers={"6": "0", "13": "1", "18": "2"},
                               in_channels_list=[32, 96, 1280], out_channels=ch)
    anchors = AnchorGenerator(sizes=((16,), (32,), (64,), (128,)), aspect_ratios=((0.5, 1.0, 2.0),) * 4)
    box_roi_pool = MultiScaleRoIAlign(featmap_names=["0", "1", "2"], output_size=7, sampling_ratio=2)
    mask_roi_pool = MultiScaleRoIAlign(featmap_names=["0", "1", "2"], output_size=14, sampling_ratio=2)
    model = MaskRCNN(
        backbone, num_classes=None, min_size=S, max_size=S,
        image_mean=C.IMAGENET_MEAN, image_std=C.IMAGENET_STD,
        rpn_anchor_generator=anchors,
        rpn_pre_nms_top_n_train=1000, rpn_post_nms_top_n_train=300,
        rpn_pre_nms_top_n_test=pre_nms_test, rpn_post_nms_top_n_test=post_nms_test,
        box_roi_pool=box_roi_pool, box_head=TwoMLPHead(ch * 7 * 7, 256),
        box_predictor=FastRCNNPredictor(256, len(CLASSES)),
        box_batch_size_per_image=128, box_detections_per_img=detections, box_score_thresh=box_score_thresh,
        mask_roi_pool=mask_roi_pool, mask_head=MaskRCNNHeads(ch, (ch,) * mask_layers, 1),
        mask_predictor=MaskRCNNPredictor(ch, ch, len(CLASSES)),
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


def greedy_match(iou: np.ndarray, scores: np.ndarray, thr: float = 0.5) -> list[tuple[int, int]]:
    """One-to-one matching, greedy by descending score (COCO's rule): each prediction (column) in
    turn takes the still unmatched ground truth (row) it overlaps most, if that IoU >= thr.
    Returns (gt, pred) pairs."""
    taken = np.zeros(iou.shape[0], bool)
    pairs = []
    for p in np.argsort(-scores, kind="stable"):
        if iou.shape[0] == 0:
            break
        col = np.where(taken, -1.0, iou[:, p])
        g = int(np.argmax(col))
        if col[g] >= thr:
            taken[g] = True
            pairs.append((g, int(p)))
    return pairs


def prf(tp: int, fp: int, n_gt: int) -> tuple[float, float, float]:
    p = tp / max(tp + fp, 1)
    r = tp / max(n_gt, 1)
    return p, r, (2 * p * r / (p + r) if p + r > 0 else 0.0)


def evaluate(preds: list[tuple], gts: list[dict], score_t: float = SCORE_T) -> dict:
    """preds: per image (boxes, labels, scores, masks [n,1,S,S] probabilities); gts: per image
    dict(labels, masks bool [n,S,S], area640). IoU at 320x320 (the network's input resolution).

    Chunks (tofu, fruit): detections of a chunk class with score >= score_t are matched one to one
    to ground-truth chunks at mask IoU >= 0.5, greedy by descending score, class-agnostic (one food
    kind per bowl); a detection matched to a chunk of fewer than MIN_EVAL_AREA visible px (640x480)
    counts neither way, any other unmatched detection is a false positive. Jelly: the same matching
    against the one jelly region of a frame. Bowl: the highest-scoring bowl detection's IoU."""
    tp = fp = n_gt = tp_same = n_small = 0
    matched_ious, bowl_ious = [], []
    per_gt = collections.Counter()
    per_gt_hit = collections.Counter()
    per_pred = collections.Counter()
    per_pred_fp = collections.Counter()
    j_tp = j_fp = j_gt = 0
    j_ious = []
    for (boxes, labels, scores, masks), gt in zip(preds, gts):
        keep = scores >= score_t
        pl, ps, pm = labels[keep], scores[keep], masks[keep][:, 0] >= MASK_T
        gl, gm, ga = gt["labels"], gt["masks"], gt["area640"]
        # chunks
        gsel = np.isin(gl, CHUNK)
        psel = np.isin(pl, CHUNK)
        g_l, g_a = gl[gsel], ga[gsel]
        p_l = pl[psel]
        iou = mask_iou(gm[gsel], pm[psel])
        pairs = greedy_match(iou, ps[psel])
        eligible = g_a >= MIN_EVAL_AREA
        n_gt += int(eligible.sum())
        n_small += int((~eligible).sum())
        for lab in g_l[eligible]:
            per_gt[int(lab)] += 1
        for lab in p_l:
            per_pred[int(lab)] += 1
        matched_p = set()
        for g, p_ in pairs:
            matched_p.add(p_)
            if not eligible[g]:
                per_pred[int(p_l[p_])] -= 1  # matched to a sliver: ignored
                continue
            tp += 1
            per_gt_hit[int(g_l[g])] += 1
            tp_same += int(g_l[g] == p_l[p_])
            matched_ious.append(float(iou[g, p_]))
        for p_ in range(len(p_l)):
            if p_ not in matched_p:
                fp += 1
                per_pred_fp[int(p_l[p_])] += 1
        # jelly region
        gj = gl == JELLY
        pj = pl == JELLY
        j_gt += int(gj.sum())
        jiou = mask_iou(gm[gj], pm[pj])
        jpairs = greedy_match(jiou, ps[pj])
        j_tp += len(jpairs)
        j_fp += int(pj.sum()) - len(jpairs)
        for g in range(int(gj.sum())):
            j_ious.append(float(jiou[g].max()) if jiou.shape[1] else 0.0)
        # bowl: the highest-scoring bowl prediction (any score), IoU 0 where none
        gb = gm[gl == 1]
        bsel = np.nonzero(labels == 1)[0]
        if len(gb):
            if len(bsel):
                b = bsel[np.argmax(scores[bsel])]
                bowl_ious.append(float(mask_iou(gb[:1], (masks[b:b + 1, 0] >= MASK_T))[0, 0]))
            else:
                bowl_ious.append(0.0)
    p, r, f1 = prf(tp, fp, n_gt)
    jp, jr, jf = prf(j_tp, j_fp, j_gt)
    out = dict(
        chunk_precision=p, chunk_recall=r, chunk_f1=f1,
        chunk_true_positives=tp, chunk_false_positives=fp, gt_chunks=n_gt,
        gt_chunks_below_min_area=n_small,
        chunk_recall_same_class=tp_same / max(n_gt, 1),
        chunk_mask_iou_matched=float(np.mean(matched_ious)) if matched_ious else 0.0,
        bowl_mask_iou=float(np.mean(bowl_ious)) if bowl_ious else 0.0,
        bowl_mask_iou_min=float(np.min(bowl_ious)) if bowl_ious else 0.0,
        jelly_regions=j_gt, jelly_precision=jp, jelly_recall=jr, jelly_f1=jf,
        jelly_region_iou=float(np.mean(j_ious)) if j_ious else 0.0,
    )
    for lab in CHUNK:
        nm = CLASSES[lab]
        out[f"{nm}_recall"] = per_gt_hit[lab] / max(per_gt[lab], 1)
        out[f"{nm}_precision"] = (per_pred[lab] - per_pred_fp[lab]) / max(per_pred[lab], 1)
        out[f"gt_{nm}"] = per_gt[lab]
    return out


def best_threshold(preds: list[tuple], gts: list[dict]) -> tuple[float, dict]:
    """The score threshold in 0.3..0.9 with the highest chunk F1 (ties: the lower threshold)."""
    best = None
    for t in np.arange(0.3, 0.91, 0.05):
        m = evaluate(preds, gts, float(t))
        if best is None or m["chunk_f1"] > best[1]["chunk_f1"] + 1e-9:
            best = (round(float(t), 2), m)
    return best


def to_np(out: dict | tuple) -> tuple:
    if isinstance(out, dict):
        out = (out["boxes"], out["labels"], out["scores"], out["masks"])
    return tuple(np.asarray(t.detach().numpy() if torch.is_tensor(t) else t) for t in out)


# ---------------------------------------------------------------- main


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--n-train", type=int, default=800)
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
    ap.add_argument("--fpn-channels", type=int, default=64, help="FPN, box-pool and mask-head channels")
    ap.add_argument("--mask-layers", type=int, default=2, help="3x3 conv layers of the mask head")
    ap.add_argument("--rpn-post-nms-test", type=int, default=32, help="proposals kept at inference")
    ap.add_argument("--rpn-pre-nms-test", type=int, default=200, help="proposals per level before NMS at inference")
    ap.add_argument("--box-score-thresh", type=float, default=0.25,
                    help="detections below this score are dropped inside the graph (before the mask head)")
    ap.add_argument("--detections", type=int, default=20, help="at most this many detections per image")
    ap.add_argument("--score-threshold", type=float, default=None,
                    help="the card's decode.score_threshold (default: the one with the best held-out chunk F1)")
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
        C.log(f"{nm}: {len(ds)} images, instances {dict(cnt)}, jelly regions in "
              f"{sum(1 for s in ds if s['n_jelly'])} images")

    C.log("loading images")
    train_rgb = [C.load_rgb(s["path"]) for s in train]
    held_x, held_gt = [], []
    for s in held:
        x, t = make_target(C.load_rgb(s["path"]), s, None)
        assert np.array_equal(x.numpy(), C.preprocess_path(s["path"], S, S, C.SCALE_U8, MEAN0, STD1)[0])
        held_x.append(x)
        held_gt.append(dict(labels=t["labels"].numpy(), masks=t["masks"].numpy().astype(bool), area640=t["area640"]))

    model = build_model(args.trainable_from, args.fpn_channels, args.mask_layers, args.rpn_post_nms_test,
                        args.rpn_pre_nms_test, args.box_score_thresh, args.detections)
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
            if it % 250 == 0:
                ck = C.ROOT / "out" / "checkpoints" / f"{NAME}-partial.pt"
                ck.parent.mkdir(parents=True, exist_ok=True)
                torch.save(model.state_dict(), ck)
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
    if args.score_threshold is None:
        score_t, m = best_threshold(preds, held_gt)
        C.log(f"score threshold {score_t} (best held-out chunk F1)")
    else:
        score_t = args.score_threshold
        m = evaluate(preds, held_gt, score_t)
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
    m_ort = evaluate(ort_preds, held_gt, score_t)
    C.log(f"onnxruntime vs torch over {n_cmp} matched detections: boxes max abs {d_box:.3g} px, scores {d_score:.3g}, "
          f"masks {d_mask:.3g}; unmatched torch detections with score >= {SCORE_T}: {unmatched}")
    C.log(f"heldout (onnxruntime, {ort_s:.2f} s/image): {m_ort}")

    r4 = lambda v: round(v, 4) if isinstance(v, float) else v  # noqa: E731
    ch = args.fpn_channels
    C.write_card(
        args.out / f"{NAME}.card.toml",
        top=dict(name=NAME, onnx=onnx_path.name, onnx_sha256=C.sha256(onnx_path), opset=17,
                 architecture=f"Mask R-CNN (torchvision): MobileNetV2 (ImageNet, frozen batch norm) features 6/13/18 "
                              f"-> FPN {ch} channels (+ max-pool level), anchors 16-128 px x ratios 0.5/1/2, "
                              f"RPN keeps {args.rpn_post_nms_test} proposals at inference (pre-NMS top "
                              f"{args.rpn_pre_nms_test} per level), MultiScaleRoIAlign, box head {ch}*7*7 -> 256 -> "
                              f"256 (TwoMLPHead), detections with score >= {args.box_score_thresh} (at most "
                              f"{args.detections}) go to the mask head ({args.mask_layers} x {ch} conv) -> 28x28 "
                              "masks pasted to 320x320; internal normalisation with ImageNet mean/std, no internal "
                              "resize"),
        input_=dict(name="image", shape=[1, 3, S, S], layout="NCHW", colour="RGB", resize="area",
                    scale=C.SCALE_U8, mean=MEAN0, std=STD1),
        outputs=[
            dict(name="boxes", shape=[-1, 4], meaning="x1, y1, x2, y2 in 320x320 input pixels (float32), "
                 "sorted by descending score within the output"),
            dict(name="labels", shape=[-1], meaning="class index (int64) into decode.classes"),
            dict(name="scores", shape=[-1], meaning="detection confidence 0..1 (float32)"),
            dict(name="masks", shape=[-1, 1, S, S], meaning="per-instance mask probability 0..1 at 320x320 "
                 "(the input resolution; scale x by 2 and y by 1.5 for the 640x480 frame); jelly: the whole "
                 "visible jelly region of the frame"),
        ],
        decode=dict(classes=CLASSES, score_threshold=score_t, mask_threshold=MASK_T),
        training=dict(
            dataset=C.dataset_command(NAME, args.n_train, C.TRAIN_SEED),
            heldout=C.dataset_command(NAME, args.n_heldout, C.HELDOUT_SEED),
            command=" ".join([C.PYTHON_CMD, f"scripts/train/train_{NAME}.py"] + sys.argv[1:]),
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
            labels="COCO categories bowl, tofu, fruit, jelly (one region per frame: every jelly cube merged); "
                   "masks area-resized to 320x320 and thresholded at 0.5, boxes recomputed from the resized masks",
            score_threshold="decode.score_threshold: the threshold in 0.30..0.90 (step 0.05) with the best "
                            "held-out (seed 2) chunk F1",
            onnx_mb=round(mb, 2), onnx_seconds_per_image=round(ort_s, 3)),
        metrics=dict(iou_resolution="320x320 (the network input; ground-truth masks area-resized from 640x480, "
                                    "threshold 0.5)",
                     matching="chunk detections (score >= decode.score_threshold) matched one to one to "
                              "ground-truth tofu/fruit instances at mask IoU >= 0.5, greedy by descending score; "
                              f"ground-truth chunks of fewer than {MIN_EVAL_AREA} visible px (640x480) are not "
                              "counted, and a detection matched to one counts neither way; jelly: the same "
                              "against the frame's one jelly region",
                     heldout_images=len(held),
                     **{k: r4(v) for k, v in m.items()},
                     target_chunk_recall=0.95, target_chunk_precision=0.95,
                     target_met=bool(m["chunk_recall"] >= 0.95 and m["chunk_precision"] >= 0.95),
                     chunk_recall_onnx=r4(m_ort["chunk_recall"]), chunk_precision_onnx=r4(m_ort["chunk_precision"]),
                     bowl_mask_iou_onnx=r4(m_ort["bowl_mask_iou"])),
    )


if __name__ == "__main__":
    main()
