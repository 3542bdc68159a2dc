"""Hindsight's compiler: structured-English robot missions to GR(1) specifications."""
