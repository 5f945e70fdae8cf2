"""Drawing the report's pages: every figure to a PNG (for the HTML) and to a one-page PDF, on the spare cores,
and the pages joined into one PDF document.

Matplotlib draws one figure at a time on one core, and drawing is nearly all of a report's time (a benchmark
campaign's report has some 80 pages, half a second each in PNG and PDF). The report's figures are built in
the calling process, from the assessment; a :class:`Renderer` sends each one, pickled (a figure made without
pyplot pickles whole), to a pool of worker processes that draw it, and gives the drawings back in the order the
figures were submitted. A figure is laid out once, by its first drawing (the PNG), and keeps that layout for
its PDF page, so both show the same figure. The pages come back as one-page PDF documents that
:func:`join_pdf` joins with pypdf, merging the font glyphs the pages share.

Nothing is lost when a worker fails: a figure the pool could not draw (a worker that died, a figure that
does not pickle) is drawn in this process instead. With one core, or a report of a few pages, everything is
drawn here and no process is started.
"""

from __future__ import annotations

import base64
import io
import os
import pickle
from concurrent.futures import Future, ProcessPoolExecutor
from dataclasses import dataclass

from matplotlib.figure import Figure

from ..campaign.executors import default_workers

#: PNG resolution of the HTML's figures (dots per inch)
PNG_DPI = 100
#: by default, a worker for every this many pages (starting one costs about a second, a page 0.3 s)
MIN_PAGES_PER_WORKER = 24


@dataclass
class Drawing:
    """One figure drawn: ``png`` base64 text ("" when not asked for) and ``pdf`` a one-page PDF document."""

    png: str
    pdf: bytes


def draw(fig: Figure, png: bool = True) -> Drawing:
    """Draw ``fig`` to a base64 PNG (when ``png``) and to a one-page PDF. The layout the first drawing computes
    is kept for the second (a constrained layout takes as long to compute as the figure to draw)."""
    text = ""
    if png:
        buf = io.BytesIO()
        fig.savefig(buf, format="png", dpi=PNG_DPI)
        fig.set_layout_engine("none")
        text = base64.b64encode(buf.getvalue()).decode("ascii")
    pdf = io.BytesIO()
    fig.savefig(pdf, format="pdf")
    return Drawing(text, pdf.getvalue())


def _draw_pickled(blob: bytes, png: bool) -> Drawing:
    """What a worker runs: the figure unpickled, then drawn."""
    return draw(pickle.loads(blob), png)


def _main_reimportable() -> bool:
    """Whether a spawned process can import this program's main module (not one read from standard input)."""
    import sys

    main = sys.modules.get("__main__")
    path = getattr(main, "__file__", None)
    return path is None or getattr(main, "__spec__", None) is not None or os.path.isfile(path)


class Renderer:
    """Draws figures on worker processes and gives the drawings back.

    ``workers`` processes draw (1: everything is drawn in this process). By default there is one per core,
    and none for fewer than :data:`MIN_PAGES_PER_WORKER` of the ``pages`` the caller expects to submit, so
    that a small report starts no process::

        with Renderer(pages=len(figures)) as r:
            handles = [r.submit(f) for f in figures]
            drawings = [r.result(h) for h in handles]

    The workers are started with ``spawn``, which imports the main module of the program afresh in each: a
    script that builds a report must keep its top level under ``if __name__ == "__main__":`` (as for any
    use of :mod:`multiprocessing`), or ask for one worker. Where the main module cannot be imported again
    (a program read from standard input) everything is drawn here.
    """

    def __init__(self, workers: int | None = None, pages: int | None = None):
        if workers is None:
            n = default_workers()
            if pages is not None:
                n = min(n, max(1, pages // MIN_PAGES_PER_WORKER))
        else:
            n = max(1, int(workers))
        if n > 1 and not _main_reimportable():
            n = 1
        self.workers = n
        #: pages drawn in this process although there were workers (the pool could not draw them)
        self.drawn_here = 0
        self._pool: ProcessPoolExecutor | None = None
        if n > 1:
            import multiprocessing

            try:  # spawn: a fresh interpreter that imports matplotlib alone, whatever the caller has loaded
                self._pool = ProcessPoolExecutor(n, mp_context=multiprocessing.get_context("spawn"))
            except (OSError, NotImplementedError, ValueError):  # no processes here (a sandbox): draw in this one
                self.workers = 1

    def submit(self, fig: Figure, png: bool = True) -> tuple[Figure, bool, Future | None]:
        """Start drawing ``fig``; :meth:`result` gives the drawing."""
        if self._pool is None:
            return fig, png, None
        try:
            return fig, png, self._pool.submit(_draw_pickled, pickle.dumps(fig), png)
        except Exception:  # noqa: BLE001 - a figure that does not pickle, a pool that broke: drawn here
            return fig, png, None

    def result(self, handle: tuple[Figure, bool, Future | None]) -> Drawing:
        """The drawing of a submitted figure (drawn here if the pool could not)."""
        fig, png, future = handle
        if future is not None:
            try:
                return future.result()
            except Exception:  # noqa: BLE001 - the worker failed: the figure is still here to draw
                pass
        if self._pool is not None:
            self.drawn_here += 1
        return draw(fig, png)

    def close(self) -> None:
        if self._pool is not None:
            self._pool.shutdown(wait=True, cancel_futures=True)
            self._pool = None

    def __enter__(self) -> "Renderer":
        return self

    def __exit__(self, *exc) -> None:
        self.close()


def join_pdf(pages: list[bytes], metadata: dict[str, str]) -> bytes:
    """One PDF document of the one-page documents ``pages``, in order, with ``metadata`` (``Title``,
    ``Creator``, ...); objects the pages share byte for byte (font glyphs) are kept once."""
    from pypdf import PdfReader, PdfWriter

    writer = PdfWriter()
    for page in pages:
        writer.append(PdfReader(io.BytesIO(page)))
    writer.add_metadata({f"/{k}": v for k, v in metadata.items()})
    writer.compress_identical_objects()  # both removals on: the defaults since pypdf 5.0
    out = io.BytesIO()
    writer.write(out)
    return out.getvalue()
