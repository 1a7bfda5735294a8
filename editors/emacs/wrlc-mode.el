;;; wrlc-mode.el --- Major mode for VRML97 and X3D classic scenes, with the wrlc language server  -*- lexical-binding: t; -*-

;; Version: 0.1
;; Package-Requires: ((emacs "27.1"))
;; Keywords: languages, vrml, x3d
;; SPDX-License-Identifier: MIT

;;; Commentary:

;; A major mode for `.wrl' (VRML97) and `.x3dv' (X3D classic encoding) scenes: `#' comments
;; and strings, highlighting of the keywords, node and field types and DEF/USE names,
;; indentation by brackets.  With Eglot it runs the `wrlc lsp' language server, which brings
;; diagnostics, hover, completion, navigation, formatting and the coding code actions
;; ("Encode IndexedFaceSet", "Decode node", "Encode all", "Decode all"); the commands
;; `wrlc-encode', `wrlc-decode', `wrlc-encode-all' and `wrlc-decode-all' run the server's
;; coding commands directly.
;;
;;   (require 'wrlc-mode)
;;   (add-hook 'wrlc-mode-hook #'eglot-ensure)
;;
;; See editors/emacs/README.md in the wrlc repository.

;;; Code:

(require 'rx)

(defgroup wrlc nil
  "VRML97 and X3D classic scenes, and the wrlc language server."
  :group 'languages
  :prefix "wrlc-")

(defcustom wrlc-program "wrlc"
  "The wrlc binary: a name on `exec-path' or an absolute file name."
  :type 'string)

(defcustom wrlc-program-args '("lsp")
  "The arguments that start wrlc's language server."
  :type '(repeat string))

(defcustom wrlc-indent-offset 2
  "Columns of indentation per open bracket."
  :type 'integer
  :safe #'integerp)

;;; Syntax

(defvar wrlc-mode-syntax-table
  (let ((table (make-syntax-table)))
    (modify-syntax-entry ?# "<" table)
    (modify-syntax-entry ?\n ">" table)
    (modify-syntax-entry ?\" "\"" table)
    (modify-syntax-entry ?\\ "\\" table)
    (modify-syntax-entry ?{ "(}" table)
    (modify-syntax-entry ?} "){" table)
    (modify-syntax-entry ?\[ "(]" table)
    (modify-syntax-entry ?\] ")[" table)
    ;; Commas are whitespace in VRML; dots separate a node name from its event in ROUTEs.
    (modify-syntax-entry ?, "." table)
    (modify-syntax-entry ?. "." table)
    (modify-syntax-entry ?' "." table)
    ;; Everything else above space may be part of a name (VRML97 Annex A), parentheses too.
    (dolist (c (string-to-list "!$%&()*+-/:;<=>?@^_`|~"))
      (modify-syntax-entry c "_" table))
    table)
  "Syntax table of `wrlc-mode'.")

;;; Highlighting

(defconst wrlc--name-tail
  (rx (* (not (any " \t\n\r\f" ?\" ?# ?' ?, ?. ?\[ ?\\ ?\] ?{ ?}))))
  "The rest of a VRML97 name after its first character (Annex A).")

(defconst wrlc--name
  (concat (rx (not (any " \t\n\r\f" digit ?+ ?- ?\" ?# ?' ?, ?. ?\[ ?\\ ?\] ?{ ?})))
          wrlc--name-tail)
  "A VRML97 name: not starting with a digit or a sign.")

(defconst wrlc-keywords '("DEF" "USE" "PROTO" "EXTERNPROTO" "ROUTE" "TO" "IS")
  "The words of VRML97's statements.")

(defconst wrlc-x3d-keywords '("PROFILE" "COMPONENT" "META" "UNIT" "IMPORT" "EXPORT" "AS")
  "The words of X3D's statements.")

(defconst wrlc-constants '("TRUE" "FALSE" "NULL")
  "The constant values.")

(defconst wrlc-access-words
  '("field" "exposedField" "eventIn" "eventOut"
    "initializeOnly" "inputOutput" "inputOnly" "outputOnly")
  "The access words of interface declarations (VRML97's and X3D's).")

(defconst wrlc-font-lock-keywords
  `(;; The header line, though it is a comment for the syntax table.
    (,(rx bos "#" (or "VRML" "X3D") (* nonl)) 0 font-lock-preprocessor-face t)
    (,(rx symbol-start (or "DEF" "USE") symbol-end (+ (any " \t\n\r")) (group (regexp wrlc--name)))
     1 font-lock-variable-name-face)
    (,(rx symbol-start (or "PROTO" "EXTERNPROTO") symbol-end (+ (any " \t\n\r")) (group (regexp wrlc--name)))
     1 font-lock-function-name-face)
    ;; ROUTE From.event TO To.event: the node names.
    (,(rx symbol-start (or "ROUTE" "TO") symbol-end (+ (any " \t\n\r")) (group (regexp wrlc--name)) (* (any " \t")) ".")
     1 font-lock-variable-name-face)
    (,(rx symbol-start (regexp (regexp-opt wrlc-keywords)) symbol-end) . font-lock-keyword-face)
    (,(rx line-start (* (any " \t")) (group (regexp (regexp-opt wrlc-x3d-keywords))) symbol-end)
     1 font-lock-preprocessor-face)
    (,(rx symbol-start (regexp (regexp-opt wrlc-constants)) symbol-end) . font-lock-constant-face)
    (,(rx symbol-start (regexp (regexp-opt wrlc-access-words)) symbol-end) . font-lock-builtin-face)
    ;; Field types (SFVec3f, MFNode, ...) and node types (a name before its body's brace).
    (,(rx symbol-start (or "SF" "MF") (any "A-Z") (* alnum) symbol-end) . font-lock-type-face)
    (,(rx symbol-start (group (any "A-Z") (regexp wrlc--name-tail)) symbol-end (* (any " \t")) "{")
     1 font-lock-type-face))
  "Highlighting of `wrlc-mode'.")

;;; Indentation

(defun wrlc--indentation ()
  "The indentation of the current line, or nil inside a string (left as it is)."
  (save-excursion
    (back-to-indentation)
    (let* ((ppss (syntax-ppss))
           (open (nth 1 ppss)))
      (cond ((nth 3 ppss) nil)
            ((null open) 0)
            (t
             ;; One step in from the line of the innermost open bracket; a line that starts
             ;; with the closing bracket lines up with that line.
             (let ((closing (looking-at-p "\\s)")))
               (goto-char open)
               (+ (current-indentation) (if closing 0 wrlc-indent-offset))))))))

(defun wrlc-indent-line ()
  "Indent the current line by its brackets."
  (interactive)
  (let ((indent (wrlc--indentation)))
    (when indent
      (if (<= (current-column) (current-indentation))
          (indent-line-to indent)
        (save-excursion (indent-line-to indent))))))

;;; The language server

(defun wrlc-server-contact (&optional _interactive)
  "The command line of wrlc's language server, for `eglot-server-programs'."
  (cons wrlc-program wrlc-program-args))

(with-eval-after-load 'eglot
  (defvar eglot-server-programs)
  (add-to-list 'eglot-server-programs '(wrlc-mode . wrlc-server-contact)))

(declare-function eglot--current-server-or-lose "eglot")
(declare-function eglot--TextDocumentIdentifier "eglot")
(declare-function eglot--pos-to-lsp-position "eglot")
(declare-function jsonrpc-request "jsonrpc")
(defvar eglot-confirm-server-initiated-edits)

(defun wrlc--execute (command &optional beg end)
  "Run the server's COMMAND on this buffer (on the nodes from BEG to END if given).
The server answers by sending its edit, which is applied without asking: it is
what the command was run for."
  (require 'eglot)
  (let* ((server (eglot--current-server-or-lose))
         (uri (plist-get (eglot--TextDocumentIdentifier) :uri))
         (arguments (if beg
                        (vector uri (list :start (eglot--pos-to-lsp-position beg)
                                          :end (eglot--pos-to-lsp-position end)))
                      (vector uri)))
         (eglot-confirm-server-initiated-edits nil))
    ;; Deferred, so that the buffer's pending changes reach the server first.
    (jsonrpc-request server :workspace/executeCommand
                     (list :command command :arguments arguments)
                     :deferred command)))

(defun wrlc--bounds ()
  "The region when it is active, else point (the node around it)."
  (if (use-region-p)
      (list (region-beginning) (region-end))
    (list (point) (point))))

(defun wrlc-encode (beg end)
  "Code the IndexedFaceSets and interpolators from BEG to END.
Interactively, those in the region, or the one around point."
  (interactive (wrlc--bounds))
  (wrlc--execute "wrlc.encode" beg end))

(defun wrlc-decode (beg end)
  "Turn the coded nodes from BEG to END back into plain ones.
Interactively, those in the region, or the one around point."
  (interactive (wrlc--bounds))
  (wrlc--execute "wrlc.decode" beg end))

(defun wrlc-encode-all ()
  "Code every IndexedFaceSet and interpolator that can be coded safely."
  (interactive)
  (wrlc--execute "wrlc.encodeAll"))

(defun wrlc-decode-all ()
  "Turn every coded node of the scene back into a plain node."
  (interactive)
  (wrlc--execute "wrlc.decodeAll"))

;;; The mode

(defvar wrlc-mode-map
  (let ((map (make-sparse-keymap)))
    (define-key map (kbd "C-c C-e") #'wrlc-encode)
    (define-key map (kbd "C-c C-d") #'wrlc-decode)
    (define-key map (kbd "C-c M-e") #'wrlc-encode-all)
    (define-key map (kbd "C-c M-d") #'wrlc-decode-all)
    map)
  "Keys of `wrlc-mode'.")

;;;###autoload
(define-derived-mode wrlc-mode prog-mode "VRML"
  "Major mode for VRML97 (.wrl) and X3D classic (.x3dv) scenes.

\\{wrlc-mode-map}"
  :syntax-table wrlc-mode-syntax-table
  (setq-local comment-start "# ")
  (setq-local comment-end "")
  (setq-local comment-start-skip "#+[ \t]*")
  (setq-local font-lock-defaults '(wrlc-font-lock-keywords))
  (setq-local indent-line-function #'wrlc-indent-line)
  (setq-local indent-tabs-mode nil)
  ;; Eglot's formatting request sends `tab-width' as the indentation step.
  (setq-local tab-width wrlc-indent-offset)
  (setq-local electric-indent-chars (append '(?\} ?\]) electric-indent-chars)))

;;;###autoload
(add-to-list 'auto-mode-alist '("\\.\\(?:wrl\\|x3dv\\)\\'" . wrlc-mode))

(provide 'wrlc-mode)
;;; wrlc-mode.el ends here
