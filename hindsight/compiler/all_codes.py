"""Every diagnostic code family loaded at once: the registry as docs/cli.md's table of codes.

The mission compiler's codes are compiler/errorcodes.py's own; the LTLMoP importer's register
themselves when compiler/ltlmop/codes.py is loaded. Importing this module loads both, so `REGISTRY`
is then complete; `python -m hindsight.compiler.all_codes` prints the table.
"""

from __future__ import annotations

from hindsight.compiler.errorcodes import REGISTRY, markdown_table
from hindsight.compiler.ltlmop.codes import CODES as LTLMOP_CODES

__all__ = ["LTLMOP_CODES", "REGISTRY", "markdown_table"]

if __name__ == "__main__":
    print(markdown_table(), end="")
