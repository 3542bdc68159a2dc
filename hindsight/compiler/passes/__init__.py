"""The compiler's passes, one pure function per module, run in order by compiler/pipeline.py."""
