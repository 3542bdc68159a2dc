"""The one analysis of missions, maps and scenarios for editors: Studio's live checks and `hindsight lsp`.

`document` analyses a text (the compiler's diagnostics, the names it may use and where each is
declared, its sentences); `queries` answers an editor's questions at an offset (completion, hover,
definition, fixes from hints, the outline); `templates` holds the sentence forms offered at a
sentence's start. Both editors call these, so what they show cannot drift apart.
"""
