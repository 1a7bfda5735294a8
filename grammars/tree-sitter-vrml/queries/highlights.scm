; VRML97 / X3D classic highlights, with the standard capture names (tree-sitter's own
; `highlight` command, Neovim). queries/helix/highlights.scm has the same patterns with
; Helix's scope names. No two patterns capture the same node, so the order does not matter
; (Neovim lets the last match win, tree-sitter-highlight and Helix the first).

(header) @keyword.directive

(comment) @comment

[
  "DEF"
  "USE"
  "PROTO"
  "EXTERNPROTO"
  "IS"
  "ROUTE"
  "TO"
  "PROFILE"
  "COMPONENT"
  "META"
  "UNIT"
  "IMPORT"
  "EXPORT"
  "AS"
] @keyword

[
  "field"
  "exposedField"
  "eventIn"
  "eventOut"
  "initializeOnly"
  "inputOutput"
  "inputOnly"
  "outputOnly"
] @keyword.modifier

; Node types where they are used, and the PROTO names that define them.
(node type: (node_type) @type)
(proto name: (node_type) @type.definition)
(externproto name: (node_type) @type.definition)

(field_type) @type.builtin

; DEF, USE, ROUTE, IMPORT and EXPORT names.
(node_name) @variable

(field_name) @property
(event_name) @property

(profile name: (name) @module)
(component name: (name) @module)
(unit category: (name) @constant)
(unit name: (name) @string.special)

(number) @number

(string) @string

(boolean) @boolean
(null) @constant.builtin

["{" "}" "[" "]"] @punctuation.bracket
"." @punctuation.delimiter
