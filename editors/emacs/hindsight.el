;;; hindsight.el --- Hindsight missions, maps and scenarios through `hindsight lsp' and eglot  -*- lexical-binding: t; -*-

;; Load it from your init file: (load "/path/to/hindsight/editors/emacs/hindsight.el").
;; Emacs 29 has eglot built in; on Emacs 28 install it first (M-x package-install RET eglot, or
;; Debian's elpa-eglot).  See docs/editors.md.

;;; Code:

(require 'eglot)

(defgroup hindsight nil "Hindsight missions." :group 'languages)

(defcustom hindsight-lsp-command '("hindsight" "lsp")
  "The language server's command: `hindsight lsp', or a virtual environment's bin/hindsight."
  :type '(repeat string))

(define-derived-mode hindsight-mode prog-mode "Hindsight"
  "Major mode for Hindsight missions (*.spec), maps (*.map.yaml) and scenarios (*.scenario.yaml)."
  (setq-local comment-start "# ")
  (setq-local comment-start-skip "#+\\s-*")
  (modify-syntax-entry ?# "<" hindsight-mode-syntax-table)
  (modify-syntax-entry ?\n ">" hindsight-mode-syntax-table)
  (modify-syntax-entry ?_ "_" hindsight-mode-syntax-table)
  (modify-syntax-entry ?' "." hindsight-mode-syntax-table))

(add-to-list 'auto-mode-alist '("\\.spec\\'" . hindsight-mode))
(add-to-list 'auto-mode-alist '("\\.map\\.yaml\\'" . hindsight-mode))
(add-to-list 'auto-mode-alist '("\\.scenario\\.yaml\\'" . hindsight-mode))
(add-to-list 'eglot-server-programs `(hindsight-mode . ,(lambda (&rest _) hindsight-lsp-command)))
(add-hook 'hindsight-mode-hook #'eglot-ensure)

(provide 'hindsight)
;;; hindsight.el ends here
