"""A small thread-safe cache of the most recently used values, by key.

What functools.lru_cache keeps, as an object the batch functions can fill too (an lru_cache
cannot be given values it did not compute): the prediction caches (sim/predict.py), the Monte
Carlo's variant curves (solver/robustness.py) and the web app's answers (web/app.py).
"""

from __future__ import annotations

import threading
from collections import OrderedDict
from collections.abc import Callable, Hashable, Sequence
from typing import Generic, TypeVar

K = TypeVar("K", bound=Hashable)
V = TypeVar("V")


class LruCache(Generic[K, V]):
    """Values by key, the ``maxsize`` most recently used kept; safe to share between threads."""

    def __init__(self, maxsize: int) -> None:
        self.maxsize = maxsize
        self._values: OrderedDict[K, V] = OrderedDict()
        self._lock = threading.Lock()

    def get(self, key: K) -> V | None:
        """The cached value (now the most recently used), or None."""
        with self._lock:
            v = self._values.get(key)
            if v is not None:
                self._values.move_to_end(key)
            return v

    def put(self, key: K, value: V) -> None:
        """Keep a value, dropping the least recently used beyond ``maxsize``."""
        with self._lock:
            self._values[key] = value
            self._values.move_to_end(key)
            while len(self._values) > self.maxsize:
                self._values.popitem(last=False)

    def get_many(
        self, keys: Sequence[K], compute: Callable[[list[K]], Sequence[V]], keep: Callable[[V], bool] | None = None
    ) -> list[V]:
        """The value of each key: the cached ones looked up, the others (each once) found together by
        ``compute(missing keys)``, one value per key, and kept unless ``keep`` refuses them."""
        found: dict[K, V] = {}
        for k in keys:
            v = self.get(k)
            if v is not None:
                found[k] = v
        missing = list(dict.fromkeys(k for k in keys if k not in found))
        if missing:
            for k, v in zip(missing, compute(missing), strict=True):
                found[k] = v
                if keep is None or keep(v):
                    self.put(k, v)
        return [found[k] for k in keys]

    def cache_clear(self) -> None:
        """Forget every value."""
        with self._lock:
            self._values.clear()

    def __len__(self) -> int:
        return len(self._values)


__all__ = ["LruCache"]
