"""`hindsight lsp`: the Language Server Protocol over stdio, answering from `hindsight.analysis`."""
