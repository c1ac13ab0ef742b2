"""Executes every notebook (*.ipynb) in the folders given, in a real Python kernel
(nbclient + ipykernel), from the source tree's root; fails naming the notebook and the cell
when a cell raises. Used by ctest's python_notebook (scripts/test.sh)."""
import os
import sys
import time
from pathlib import Path

import nbformat
from nbclient import NotebookClient
from nbclient.exceptions import CellExecutionError

ROOT = Path(__file__).resolve().parents[2]


def main(folders):
    books = sorted(p for f in folders for p in Path(f).glob("*.ipynb"))
    if not books:
        print("run_notebooks: no notebook found in " + ", ".join(folders), file=sys.stderr)
        return 1
    for book in books:
        nb = nbformat.read(book, as_version=4)
        start = time.time()
        client = NotebookClient(nb, timeout=240, kernel_name="python3", resources={"metadata": {"path": str(ROOT)}})
        try:
            client.execute()
        except CellExecutionError as e:
            print(f"run_notebooks: {book}: a cell failed:\n{e}", file=sys.stderr)
            return 1
        print(f"run_notebooks: {book}: {len(nb.cells)} cells ran in {time.time() - start:.1f} s")
    return 0


if __name__ == "__main__":
    os.chdir(ROOT)
    os.environ.setdefault("PYDEVD_DISABLE_FILE_VALIDATION", "1")  # the kernel's debugger notice
    sys.exit(main(sys.argv[1:] or [str(ROOT / "examples")]))
