; DEF names are definitions; USE, ROUTE and EXPORT names refer to them. VRML97 gives each
; PROTO its own name scope (a DEF inside a PROTO body is not visible outside it), and the
; names a PROTO's interface declares are what IS refers to in its body.

(source_file) @local.scope
(proto) @local.scope

(node name: (node_name) @local.definition)

(use name: (node_name) @local.reference)
(route from_node: (node_name) @local.reference)
(route to_node: (node_name) @local.reference)
(export name: (node_name) @local.reference)

(proto interface: (interface (interface_declaration name: (field_name) @local.definition)))
(is_binding name: (field_name) @local.reference)
