/**
 * @file Tree-sitter grammar for VRML97 (ISO/IEC 14772-1) and the X3D classic encoding's
 *       statements (PROFILE, COMPONENT, META, UNIT, IMPORT, EXPORT, the X3D access words).
 * @license MIT OR Apache-2.0
 *
 * Written for the wrlc project from the VRML97 grammar (Annex A). The shape follows what the
 * project's own parser (server/syntax) accepts: field types are not known here, so an
 * unbracketed value is a run of numbers, one string, TRUE/FALSE, NULL, a node or USE, and
 * the scene layer is left to check it against the field's type.
 */

/// <reference types="tree-sitter-cli/dsl" />
// @ts-check

// VRML97 Annex A.2: IdRestChars are every byte above 0x20 except " # ' , . [ \ ] { } and
// 0x7f; IdFirstChar also excludes digits, + and -. Characters above 0x7f are allowed.
const ID_FIRST = /[^\x00-\x20"#',.\[\\\]{}\x7f0-9+\-]/;
const ID_REST = /[^\x00-\x20"#',.\[\\\]{}\x7f]/;

module.exports = grammar({
  name: 'vrml',

  // Commas are whitespace in VRML97; a byte-order mark may stand before the header.
  extras: $ => [/[\s,\uFEFF]/, $.comment],

  word: $ => $.identifier,

  // VRML97's keywords are never names (Annex A.1). X3D's words (PROFILE, AS, inputOnly, ...)
  // stay contextual, as in the project's parser: VRML97 files may use them as names. In an
  // ABI 15 parser (what `tree-sitter generate` makes by default) this keeps the lexer from
  // reading a keyword as an `identifier` where no keyword fits. The committed parser is
  // ABI 14, for the editors whose tree-sitter is older than 0.25, and ABI 14 has no
  // reserved-word tables: there the set only changes how parse states are merged. Error
  // recovery depends on those states, and tests/recovery.rs passes with the set, not without
  // it (it passes with the ABI 15 parser too, as does test/corpus).
  reserved: {
    global: _ => [
      'DEF', 'EXTERNPROTO', 'FALSE', 'IS', 'NULL', 'PROTO', 'ROUTE', 'TO', 'TRUE', 'USE',
      'eventIn', 'eventOut', 'exposedField', 'field',
    ],
  },

  rules: {
    source_file: $ => seq(optional($.header), repeat($._statement)),

    // The first line: `#VRML V2.0 utf8`, `#X3D V3.2 utf8`. Any other first-line comment is an
    // ordinary comment.
    header: _ => token(prec(2, /#(VRML|X3D)[^\r\n]*/)),

    comment: _ => token(prec(-1, /#[^\r\n]*/)),

    _statement: $ => choice(
      $.node,
      $.use,
      $.proto,
      $.externproto,
      $.route,
      $.profile,
      $.component,
      $.meta,
      $.unit,
      $.import,
      $.export,
    ),

    // ---- nodes ------------------------------------------------------------------------------

    // A node type is an `identifier` where a statement or value starts, and a `_name` after DEF
    // (see `_name`).
    node: $ => seq(
      choice(
        field('type', alias($.identifier, $.node_type)),
        seq('DEF', field('name', $._node_name), field('type', alias($._name, $.node_type))),
      ),
      field('body', $.node_body),
    ),

    use: $ => seq('USE', field('name', $._node_name)),

    node_body: $ => seq('{', repeat($._body_item), '}'),

    // Script-style interface declarations are accepted in every node body (the scene layer
    // reports them outside Script), and so are ROUTE, PROTO and EXTERNPROTO (Annex A allows
    // them in node bodies).
    _body_item: $ => choice(
      $.field,
      $.interface_declaration,
      $.proto,
      $.externproto,
      $.route,
    ),

    field: $ => seq(
      field('name', alias($.identifier, $.field_name)),
      choice($._field_value, $.is_binding),
    ),

    is_binding: $ => seq('IS', field('name', $._field_name)),

    _field_value: $ => choice(
      repeat1(field('value', $.number)),
      field('value', choice($.string, $.boolean, $.null, $.list, $.node, $.use)),
    ),

    list: $ => seq('[', repeat($._list_item), ']'),

    _list_item: $ => choice($.number, $.string, $.boolean, $.null, $.node, $.use),

    // ---- PROTO and EXTERNPROTO --------------------------------------------------------------

    proto: $ => seq(
      'PROTO',
      field('name', alias($._name, $.node_type)),
      field('interface', $.interface),
      field('body', $.proto_body),
    ),

    interface: $ => seq('[', repeat($.interface_declaration), ']'),

    // `eventIn SFTime set_t`, `field SFFloat f 1`, and in a PROTO body or Script the IS forms.
    interface_declaration: $ => choice(
      seq(
        field('access', $._event_access),
        field('type', $._field_type),
        field('name', $._field_name),
        optional($.is_binding),
      ),
      seq(
        field('access', $._field_access),
        field('type', $._field_type),
        field('name', $._field_name),
        choice($._field_value, $.is_binding),
      ),
    ),

    _event_access: _ => choice('eventIn', 'eventOut', 'inputOnly', 'outputOnly'),
    _field_access: _ => choice('field', 'exposedField', 'initializeOnly', 'inputOutput'),

    proto_body: $ => seq('{', repeat($._statement), '}'),

    externproto: $ => seq(
      'EXTERNPROTO',
      field('name', alias($._name, $.node_type)),
      field('interface', alias($.extern_interface, $.interface)),
      field('url', choice($.string, $.list)),
    ),

    // An EXTERNPROTO declares names and types only, no values.
    extern_interface: $ => seq(
      '[',
      repeat(alias($.extern_declaration, $.interface_declaration)),
      ']',
    ),

    extern_declaration: $ => seq(
      field('access', choice($._event_access, $._field_access)),
      field('type', $._field_type),
      field('name', $._field_name),
    ),

    // ---- ROUTE ------------------------------------------------------------------------------

    route: $ => seq(
      'ROUTE',
      field('from_node', $._node_name),
      '.',
      field('from_event', $._event_name),
      'TO',
      field('to_node', $._node_name),
      '.',
      field('to_event', $._event_name),
    ),

    // ---- X3D classic statements -------------------------------------------------------------

    profile: $ => seq('PROFILE', field('name', $._x3d_name)),

    // `COMPONENT H-Anim:1`: the colon is a name character, so name and level are one word, as
    // the project's parser reads them.
    component: $ => seq('COMPONENT', field('name', $._x3d_name)),

    meta: $ => seq('META', field('key', $.string), field('value', $.string)),

    unit: $ => seq(
      'UNIT',
      field('category', $._x3d_name),
      field('name', $._x3d_name),
      field('factor', $.number),
    ),

    import: $ => seq(
      'IMPORT',
      field('inline', $._node_name),
      '.',
      field('exported', $._node_name),
      optional(seq('AS', field('as', $._node_name))),
    ),

    export: $ => seq(
      'EXPORT',
      field('name', $._node_name),
      optional(seq('AS', field('as', $._node_name))),
    ),

    // ---- names and values -------------------------------------------------------------------

    // Names. Where a statement or a body item may start (a node type, a field name), a name is
    // an `identifier`, the grammar's word token, through which keywords are matched. Every
    // other name (after DEF, USE, IS, PROTO, EXTERNPROTO, ROUTE, TO, '.', an access word, ...)
    // is a `_name`: the same characters, but a token of its own. A parse state that takes a
    // `_name` does not take an `identifier`, so when error recovery looks back for a state in
    // which the next word fits, it finds the start of a statement or body item, not the name
    // slot of a half-typed DEF, PROTO or ROUTE: a typo there does not pull the statements
    // after it in word by word.
    _node_name: $ => alias($._name, $.node_name),
    _field_name: $ => alias($._name, $.field_name),
    // A ROUTE's event name follows its '.' with no space between (as in every file of the
    // corpus), as a token of its own that only comes right after a '.': a half-typed
    // `ROUTE a.b TO c.` does not take the next line's first word for its event, and error
    // recovery never goes back into a ROUTE.
    _event_name: $ => alias($._event_word, $.event_name),
    _field_type: $ => alias($._name, $.field_type),
    _x3d_name: $ => alias($._name, $.name),

    identifier: _ => token(seq(ID_FIRST, repeat(ID_REST))),
    _name: _ => token(prec(-1, seq(ID_FIRST, repeat(ID_REST)))),
    _event_word: _ => token.immediate(prec(-1, seq(ID_FIRST, repeat(ID_REST)))),

    // Decimal with optional fraction and exponent, or hexadecimal (SFInt32, SFImage pixels).
    number: _ => token(seq(
      optional(/[+-]/),
      choice(
        /0[xX][0-9a-fA-F]+/,
        seq(
          choice(/[0-9]+(\.[0-9]*)?/, /\.[0-9]+/),
          optional(/[eE][+-]?[0-9]+/),
        ),
      ),
    )),

    // Strings may span lines; a backslash escapes the next character (\" and \\ in VRML97).
    // One token, so that error recovery, which lexes without context, never reads the inside
    // of a string (a Script's JavaScript, a URL with '#') as VRML.
    string: _ => token(seq('"', repeat(choice(/[^"\\]/, /\\(.|\r?\n)/)), '"')),

    boolean: _ => choice('TRUE', 'FALSE'),

    null: _ => 'NULL',
  },
});
