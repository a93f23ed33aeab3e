"""Input and output plumbing shared by every stage: reading JSON and TOML input files with
field-named errors (:mod:`.files`), output folders that appear whole or not at all with their
manifest (:mod:`.outdir`), and the canonical JSON text the tool prints and writes
(:mod:`.jsonfmt`), the progress hook (:mod:`.progress`) and the small LRU the caches share
(:mod:`.lru`). No physics and no stage logic; everything above may import it."""

__all__: list[str] = []
