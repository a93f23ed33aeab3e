"""io/lru.py: the small LRU the prediction caches, the Monte Carlo's curves and the web app share."""

import math

from ppsa_designer.io.lru import LruCache


def test_least_recently_used_is_dropped():
    c: LruCache[str, int] = LruCache(maxsize=2)
    c.put("a", 1)
    c.put("b", 2)
    assert c.get("a") == 1  # "a" is now the most recent
    c.put("c", 3)
    assert c.get("b") is None and c.get("a") == 1 and c.get("c") == 3
    c.cache_clear()
    assert len(c) == 0


def test_get_many_computes_each_missing_key_once_and_keeps_what_keep_allows():
    c: LruCache[int, float] = LruCache(maxsize=8)
    c.put(1, 10.0)
    asked = []

    def compute(missing):
        asked.append(list(missing))
        return [math.nan if k == 3 else 10.0 * k for k in missing]

    got = c.get_many([2, 1, 3, 2], compute, keep=lambda v: not math.isnan(v))
    assert got[:2] == [20.0, 10.0] and math.isnan(got[2]) and got[3] == 20.0
    assert asked == [[2, 3]]  # the cached key not asked, the repeated one asked once
    assert c.get(2) == 20.0 and c.get(3) is None  # NaN not kept
