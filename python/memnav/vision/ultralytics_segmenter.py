"""YOLO instance segmentation through the ultralytics API, offline.

The weights come from a file the user names (``perception.segmenter_weights``); nothing is
ever downloaded. Before ultralytics is imported, ``YOLO_OFFLINE=1`` stops its online checks
and ``YOLO_CONFIG_DIR`` points its settings file at a writable folder of ours, so that it
neither phones home nor writes into the user's home on a read-only robot image.
Images are RGB uint8 (H x W x 3); ultralytics reads numpy images as BGR, so they are
flipped on the way in.
"""

from __future__ import annotations

import os
import tempfile
import time
from pathlib import Path
from typing import Sequence

import numpy as np

from .segmenter import Mask

__all__ = ["UltralyticsSegmenter", "import_ultralytics"]


def import_ultralytics(config_dir: str | os.PathLike | None = None):
    """ultralytics' YOLO class, imported with the offline settings in place. Raises
    ImportError with the install command when torch or ultralytics is missing."""
    os.environ["YOLO_OFFLINE"] = "1"
    folder = Path(config_dir) if config_dir else Path(tempfile.gettempdir()) / "memnav-ultralytics"
    folder.mkdir(parents=True, exist_ok=True)
    os.environ.setdefault("YOLO_CONFIG_DIR", str(folder))
    try:
        from ultralytics import YOLO
    except ImportError as e:
        raise ImportError("the YOLO segmenter needs torch, torchvision and ultralytics: run "
                          "`bash scripts/setup.sh` (it installs a matching pair), or see the README") from e
    return YOLO


class UltralyticsSegmenter:
    """``UltralyticsSegmenter(weights=PATH, classes=[0], conf=0.25, device="cpu")``.

    ``weights``: a segmentation model file (.pt) on disk. ``classes``: class ids to keep
    (COCO 0 = person). ``conf``: smallest score. ``device``: torch device ("cpu", "cuda",
    "cuda:0"). ``imgsz``: inference size [px]. Raises FileNotFoundError for a missing file
    (a bare name such as "yolo11n-seg.pt" would make ultralytics download it) and
    ValueError for a model that does not segment.
    """

    def __init__(self, weights: str | os.PathLike, classes: Sequence[int] = (0,), conf: float = 0.25,
                 device: str = "cpu", imgsz: int = 640, config_dir: str | os.PathLike | None = None):
        path = Path(weights)
        if not path.is_file():
            raise FileNotFoundError(f"segmenter weights not found: '{path}' (memnav never downloads weights; "
                                    f"give the path of a .pt file)")
        if not 0.0 <= conf <= 1.0:
            raise ValueError(f"conf = {conf} must be in [0, 1]")
        YOLO = import_ultralytics(config_dir)
        self.model = YOLO(str(path), task="segment")
        if self.model.task != "segment":
            raise ValueError(f"'{path}' is a {self.model.task} model, not a segmentation model")
        self.classes = [int(c) for c in classes]
        self.conf = float(conf)
        self.device = device
        self.imgsz = int(imgsz)
        self.last_ms = 0.0  # wall time of the last segment() call [ms]

    @property
    def names(self) -> dict:
        """Class id -> name, as the model knows them."""
        return dict(self.model.names)

    def segment(self, images: Sequence[np.ndarray]) -> list[Mask]:
        """Masks at each image's full resolution, for the kept classes."""
        batch = []
        for k, img in enumerate(images):
            img = np.asarray(img)
            if img.ndim != 3 or img.shape[2] != 3 or img.dtype != np.uint8:
                raise ValueError(f"image {k} must be an H x W x 3 uint8 RGB array, got {img.dtype} {img.shape}")
            batch.append(np.ascontiguousarray(img[..., ::-1]))
        if not batch:
            return []
        t0 = time.perf_counter()
        results = self.model.predict(batch, conf=self.conf, classes=self.classes, device=self.device,
                                     imgsz=self.imgsz, retina_masks=True, verbose=False)
        out = []
        for camera, r in enumerate(results):
            if r.masks is None:
                continue
            pixels = r.masks.data.cpu().numpy() > 0.5
            cls = r.boxes.cls.cpu().numpy().astype(int)
            score = r.boxes.conf.cpu().numpy()
            out.extend(Mask(camera, pixels[i], int(cls[i]), float(score[i])) for i in range(len(cls)))
        self.last_ms = (time.perf_counter() - t0) * 1e3
        return out
