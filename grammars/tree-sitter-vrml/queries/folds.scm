; Folds: node bodies, value lists, PROTO and EXTERNPROTO interfaces, PROTO bodies.

[
  (node_body)
  (list)
  (interface)
  (proto_body)
] @fold
