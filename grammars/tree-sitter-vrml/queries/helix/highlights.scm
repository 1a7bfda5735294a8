; VRML97 / X3D classic highlights for Helix, with Helix's scope names: the same patterns
; as ../highlights.scm. Copy this file to runtime/queries/vrml/highlights.scm.
; No two patterns capture the same node, so their order does not matter.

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
] @keyword.storage.modifier

; Node types where they are used, and the PROTO names that define them.
(node type: (node_type) @type)
(proto name: (node_type) @type)
(externproto name: (node_type) @type)

(field_type) @type.builtin

; DEF, USE, ROUTE, IMPORT and EXPORT names.
(node_name) @variable

(field_name) @variable.other.member
(event_name) @variable.other.member

(profile name: (name) @namespace)
(component name: (name) @namespace)
(unit category: (name) @constant)
(unit name: (name) @string.special.symbol)

(number) @constant.numeric

(string) @string

(boolean) @constant.builtin.boolean
(null) @constant.builtin

["{" "}" "[" "]"] @punctuation.bracket
"." @punctuation.delimiter
