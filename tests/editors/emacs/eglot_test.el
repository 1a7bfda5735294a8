;;; eglot_test.el --- wrlc-mode and `wrlc lsp' in Emacs with Eglot  -*- lexical-binding: t; -*-

;; Run by server/cli/tests/editor_emacs.rs as
;;   emacs -q --batch -l eglot_test.el
;; (-q, not -Q: no init file, but the site files, which make Debian's elpa-eglot available)
;; with these environment variables:
;;   WRLC   the wrlc binary
;;   SCENE  a copy of samples/sample.wrl with one mistake: the field `speed' misspelled `sped'
;; Prints one line per check and "N passed, N failed"; exits with 1 when any check failed.
;;
;; Every wait polls with a generous timeout; no check depends on how long anything takes.

(require 'cl-lib)

(defvar wrlc-test-passed 0)
(defvar wrlc-test-failed 0)

(defun wrlc-test-out (format-string &rest args)
  (princ (concat (apply #'format format-string args) "\n")))

(defun wrlc-test-check (ok what &optional detail)
  (if ok
      (progn (cl-incf wrlc-test-passed) (wrlc-test-out "ok: %s" what))
    (cl-incf wrlc-test-failed)
    (wrlc-test-out "FAILED: %s%s" what (if detail (format ": %S" detail) ""))))

(defun wrlc-test-finish ()
  (wrlc-test-out "%d passed, %d failed" wrlc-test-passed wrlc-test-failed)
  (kill-emacs (if (zerop wrlc-test-failed) 0 1)))

(defun wrlc-test-wait (predicate seconds)
  "Poll PREDICATE until it is non-nil or SECONDS have passed; return its last value."
  (let ((deadline (+ (float-time) seconds))
        value)
    (while (and (not (setq value (funcall predicate)))
                (< (float-time) deadline))
      (accept-process-output nil 0.05))
    value))

(defun wrlc-test-count (needle)
  "How many times NEEDLE occurs in the current buffer."
  (save-excursion
    (goto-char (point-min))
    (let ((case-fold-search nil) (n 0))
      (while (search-forward needle nil t) (cl-incf n))
      n)))

(defun wrlc-test-line-of (needle)
  "The line number of the first NEEDLE in the current buffer."
  (save-excursion
    (goto-char (point-min))
    (let ((case-fold-search nil))
      (and (search-forward needle nil t) (line-number-at-pos)))))

(defun wrlc-test-diagnostics ()
  "The buffer's Flymake diagnostics, as the user sees them (Flymake asked to report first)."
  (flymake-start)
  (flymake-diagnostics))

(defun wrlc-test-diagnostics-at (line)
  "The diagnostics once there is exactly one and it is on LINE (nil until then)."
  (let ((diags (wrlc-test-diagnostics)))
    (and (= (length diags) 1)
         (= (line-number-at-pos (flymake-diagnostic-beg (car diags))) line)
         diags)))

(defun wrlc-test-pick-action (beg end title)
  "Run `eglot-code-actions' interactively from BEG to END, picking the action TITLE as a
user would in the completion prompt; return the titles that were offered."
  (let (offered)
    (cl-letf (((symbol-function 'completing-read)
               (lambda (_prompt collection &rest _)
                 (setq offered (mapcar #'car collection))
                 title))
              ;; A key press, not a mouse click: the prompt, not a popup menu.
              (last-nonmenu-event ?\r))
      (eglot-code-actions beg end nil t))
    offered))

(condition-case err
    (let* ((here (file-name-directory (or load-file-name buffer-file-name)))
           (wrlc (getenv "WRLC"))
           (scene (getenv "SCENE")))
      (add-to-list 'load-path (expand-file-name "../../../editors/emacs" here))
      (require 'wrlc-mode)
      (require 'eglot)
      (wrlc-test-out "client: Emacs %s, %s" emacs-version (locate-library "eglot"))
      (setq wrlc-program wrlc)
      (add-hook 'wrlc-mode-hook #'eglot-ensure)
      ;; A setting the server reads with workspace/configuration, and whose effect shows: the
      ;; coded nodes' declarations become EXTERNPROTOs naming this file.
      (setq-default eglot-workspace-configuration '(:wrlc (:decoders "extern:wrlc-decoders.wrl")))

      ;; The mode alone: highlighting, indentation, comments.
      (with-temp-buffer
        (insert "#VRML V2.0 utf8\nDEF Top Transform {\nchildren [\nShape { geometry Box { } }\n]\n}\n"
                "PROTO Post [ field SFFloat height 1 ] { Group { } }\nROUTE Top.a TO Top.b # a note\n")
        (wrlc-mode)
        (font-lock-ensure)
        (let ((face-at (lambda (needle)
                         (goto-char (point-min))
                         (search-forward needle)
                         (get-text-property (match-beginning 0) 'face))))
          (wrlc-test-check (eq (funcall face-at "#VRML") 'font-lock-preprocessor-face) "the header is highlighted")
          (wrlc-test-check (eq (funcall face-at "DEF") 'font-lock-keyword-face) "DEF is a keyword")
          (wrlc-test-check (eq (funcall face-at "Top") 'font-lock-variable-name-face) "the DEF name")
          (wrlc-test-check (eq (funcall face-at "Transform") 'font-lock-type-face) "a node type")
          (wrlc-test-check (eq (funcall face-at "field") 'font-lock-builtin-face) "an access word")
          (wrlc-test-check (eq (funcall face-at "SFFloat") 'font-lock-type-face) "a field type")
          (wrlc-test-check (eq (funcall face-at "# a note") 'font-lock-comment-delimiter-face) "a comment"))
        (indent-region (point-min) (point-max))
        (wrlc-test-check (string-prefix-p
                          "#VRML V2.0 utf8\nDEF Top Transform {\n  children [\n    Shape { geometry Box { } }\n  ]\n}\n"
                          (buffer-string))
                         "indentation by brackets" (buffer-string))
        (wrlc-test-check (equal comment-start "# ") "comment-start is #"))

      ;; The scene, with Eglot started by the mode hook.
      (find-file scene)
      (wrlc-test-check (eq major-mode 'wrlc-mode) "a .wrl file opens in wrlc-mode" major-mode)
      ;; `eglot-ensure' connects from `post-command-hook', which a batch session never runs.
      (run-hooks 'post-command-hook)
      (wrlc-test-check (wrlc-test-wait (lambda () (and (eglot-current-server) eglot--managed-mode)) 20)
                       "Eglot starts wrlc lsp and manages the buffer")
      (let ((server (eglot-current-server)))
        (wrlc-test-check (eglot--server-capable :codeActionProvider) "the server offers code actions")

        ;; Diagnostics: the one mistake, on its line, as an error with the server's message.
        (let* ((line (wrlc-test-line-of "sped 2"))
               (diags (wrlc-test-wait (lambda () (wrlc-test-diagnostics-at line)) 20))
               (diag (car diags)))
          (wrlc-test-check diags "one diagnostic, on the misspelled field's line" (wrlc-test-diagnostics))
          (when diag
            (wrlc-test-check (memq (flymake-diagnostic-type diag) '(eglot-error :error))
                             "it is an error" (flymake-diagnostic-type diag))
            (wrlc-test-check (string-match-p "NavigationInfo has no field 'sped'; did you mean 'speed'\\?"
                                             (flymake-diagnostic-text diag))
                             "with the server's message" (flymake-diagnostic-text diag))))

        ;; The encode code action on the first IndexedFaceSet, picked from Eglot's prompt.
        (let* ((plain (wrlc-test-count "geometry IndexedFaceSet {"))
               (at (save-excursion
                     (goto-char (point-min))
                     (search-forward "geometry IndexedFaceSet")
                     (- (point) (length "IndexedFaceSet"))))
               (offered (wrlc-test-pick-action at at "Encode IndexedFaceSet")))
          (wrlc-test-check (= plain 3) "the sample has three plain IndexedFaceSets" plain)
          (wrlc-test-check (and (member "Encode IndexedFaceSet" offered) (member "Encode all" offered))
                           "Encode IndexedFaceSet and Encode all are offered" offered)
          (wrlc-test-check (= (wrlc-test-count "CodedIndexedFaceSet {") 1) "the buffer has one coded mesh"
                           (wrlc-test-count "CodedIndexedFaceSet {"))
          (wrlc-test-check (and (= (wrlc-test-count "EXTERNPROTO CodedIndexedFaceSet") 1)
                                (= (wrlc-test-count "\"wrlc-decoders.wrl#CodedIndexedFaceSet\"") 1))
                           "and its declaration, an EXTERNPROTO as the decoders setting asks")
          (wrlc-test-check (= (wrlc-test-count "geometry IndexedFaceSet {") (1- plain))
                           "the other meshes stay plain")
          (wrlc-test-check (string-prefix-p "#VRML V2.0 utf8\n" (buffer-string)) "the header stays first"))

        ;; Saved, the server decodes every coded node: the only diagnostic is still the
        ;; mistake, now further down (the declarations went in above it).
        (save-buffer)
        (let ((line (wrlc-test-line-of "sped 2")))
          (wrlc-test-check (> line 14) "the mistake moved down" line)
          (wrlc-test-check (wrlc-test-wait (lambda () (wrlc-test-diagnostics-at line)) 30)
                           "after the save, still just the mistake (the coded mesh decodes)"
                           (mapcar #'flymake-diagnostic-text (wrlc-test-diagnostics))))

        ;; wrlc-decode-all: the server's command, whose edit comes back as workspace/applyEdit.
        (wrlc-decode-all)
        (wrlc-test-check (wrlc-test-wait (lambda () (zerop (wrlc-test-count "Coded"))) 30)
                         "Decode all leaves no coded node" (wrlc-test-count "Coded"))
        (wrlc-test-check (= (wrlc-test-count "geometry IndexedFaceSet {") 3) "three plain meshes again")
        (wrlc-test-check (zerop (wrlc-test-count "PROTO Coded")) "the coded PROTO declarations are gone")

        ;; The quick fix for the mistake; then, saved, no diagnostic is left.
        (let* ((at (save-excursion (goto-char (point-min)) (search-forward "sped") (match-beginning 0)))
               (offered (wrlc-test-pick-action at at "Change to 'speed'")))
          (wrlc-test-check (member "Change to 'speed'" offered) "the quick fix is offered" offered)
          (wrlc-test-check (and (zerop (wrlc-test-count "sped 2")) (= (wrlc-test-count "  speed 2\n") 1))
                           "the quick fix renames the field"))
        (save-buffer)
        (wrlc-test-check (wrlc-test-wait (lambda () (null (wrlc-test-diagnostics))) 30)
                         "no diagnostic is left"
                         (mapcar #'flymake-diagnostic-text (wrlc-test-diagnostics)))

        ;; Formatting through the server indents as the mode does: two spaces.
        (save-excursion
          (goto-char (point-min))
          (search-forward "  title \"wrlc sample scene\"")
          (delete-region (line-beginning-position) (+ (line-beginning-position) 2)))
        (eglot-format-buffer)
        (wrlc-test-check (= (wrlc-test-count "\n  title \"wrlc sample scene\"\n") 1)
                         "eglot-format-buffer indents with two spaces"
                         (buffer-substring (point-min) (min (point-max) 300)))
        (wrlc-test-check (zerop (wrlc-test-count "\t")) "and no tab")

        (eglot-shutdown server))
      (wrlc-test-finish))
  (error
   (wrlc-test-check nil "the test ran to its end" err)
   (wrlc-test-finish)))

;;; eglot_test.el ends here
