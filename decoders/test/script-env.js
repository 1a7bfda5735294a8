// A stand-in for a VRML97 browser's Script environment, to run the dist/ decoders as a browser
// does: the Script's fields are globals, SFNode fields are nodes whose fields can be read and
// assigned (directOutput), MF and SF constructors exist, and Browser.print reports.
//
// Two flavours:
//   'vrml97': only the portable API (MF constructors, element assignment, SF objects indexed
//             [0..n-1]); assigning a plain array to an MF field is refused, as a VRML97
//             browser would.
//   'xite':   as X_ITE 15: MF fields also have getValue() (a typed array, longer than the
//             field: its capacity) and setValue(flat array or typed array).
'use strict';
var vm = require('vm');

var MF_TYPES = {
  MFFloat: { dims: 1, array: Float32Array },
  MFInt32: { dims: 1, array: Int32Array },
  MFVec2f: { dims: 2, array: Float32Array },
  MFVec3f: { dims: 3, array: Float32Array },
  MFColor: { dims: 3, array: Float32Array },
  MFRotation: { dims: 4, array: Float64Array },
  MFString: { dims: 1, array: null },
};
var SF_TYPES = { SFVec2f: ['x', 'y'], SFVec3f: ['x', 'y', 'z'], SFColor: ['r', 'g', 'b'], SFRotation: ['x', 'y', 'z', 'angle'] };
var SF_OF = { MFVec2f: 'SFVec2f', MFVec3f: 'SFVec3f', MFColor: 'SFColor', MFRotation: 'SFRotation' };

// A problem with how the Script used the API: recorded, reported as a mismatch.
function ApiError(message) {
  this.message = message;
}

function makeSF(name) {
  var names = SF_TYPES[name];
  function SF() {
    for (var i = 0; i < names.length; i++) this[i] = arguments[i] === undefined ? 0 : +arguments[i];
  }
  names.forEach(function (n, i) {
    Object.defineProperty(SF.prototype, n, {
      get: function () {
        return this[i];
      },
      set: function (v) {
        this[i] = +v;
      },
    });
  });
  SF.prototype.sfType = name;
  return SF;
}

function Env(flavour) {
  var env = this;
  this.flavour = flavour;
  this.xite = flavour === 'xite';
  this.problems = [];
  this.printed = [];
  this.SF = {};
  this.MF = {};
  Object.keys(SF_TYPES).forEach(function (n) {
    env.SF[n] = makeSF(n);
  });
  Object.keys(MF_TYPES).forEach(function (n) {
    env.MF[n] = env.makeMF(n);
  });
}

Env.prototype.problem = function (message) {
  this.problems.push(message);
  throw new ApiError(message);
};

Env.prototype.makeMF = function (name) {
  var env = this, t = MF_TYPES[name], sfName = SF_OF[name];
  function MF() {
    this.length = 0;
    for (var i = 0; i < arguments.length; i++) this[i] = arguments[i];
    this.length = arguments.length;
  }
  MF.prototype.mfType = name;
  if (env.xite) {
    MF.prototype.getValue = function () {
      if (!t.array) return env.flatten(this, name);
      var flat = env.flatten(this, name), cap = flat.length + 7, a = new t.array(cap), i;
      a.set(flat);
      for (i = flat.length; i < cap; i++) a[i] = t.array === Int32Array ? 12345 : NaN;
      return a;
    };
    MF.prototype.setValue = function (v) {
      var flat = env.flatten(v, name), i;
      env.fill(this, name, flat);
      for (i = 0; i < flat.length; i++) if (typeof flat[i] !== 'number') env.problem(name + '.setValue: not a number');
    };
  }
  MF.sfName = sfName;
  return MF;
};

// A new MF value of type name holding the flat numbers.
Env.prototype.mf = function (name, flat) {
  var m = new this.MF[name]();
  this.fill(m, name, flat);
  return m;
};

Env.prototype.fill = function (m, name, flat) {
  var t = MF_TYPES[name], SF = this.SF[SF_OF[name]], n = flat.length / t.dims, i, j, e, store = t.array ? new t.array(flat) : flat.slice();
  for (i = 0; i < m.length; i++) delete m[i];
  for (i = 0; i < n; i++) {
    if (t.dims === 1) {
      m[i] = store[i];
    } else {
      e = new SF();
      for (j = 0; j < t.dims; j++) e[j] = store[t.dims * i + j];
      m[i] = e;
    }
  }
  m.length = n;
};

// The flat numbers of a value assigned to an MF field of type name.
Env.prototype.flatten = function (v, name) {
  var t = MF_TYPES[name], out = [], i, j, e, n;
  if (v === null || typeof v !== 'object') this.problem(name + ': assigned ' + v);
  if (v.mfType) {
    if (v.mfType !== name) this.problem(name + ': assigned an ' + v.mfType);
    n = v.length;
    if (!(n >= 0) || Math.floor(n) !== n) this.problem(name + ': bad length ' + n);
    for (i = 0; i < n; i++) {
      e = v[i];
      if (t.dims === 1) {
        if (typeof e !== (t.array ? 'number' : 'string')) this.problem(name + '[' + i + '] is ' + e);
        out.push(e);
      } else {
        if (!e || e.sfType !== SF_OF[name]) this.problem(name + '[' + i + '] is not an ' + SF_OF[name]);
        for (j = 0; j < t.dims; j++) out.push(e[j]);
      }
    }
    return this.checked(out, name);
  }
  if (!this.xite) this.problem(name + ': a plain array was assigned (not portable VRML97)');
  if (v.length % t.dims) this.problem(name + ': ' + v.length + ' numbers, not a multiple of ' + t.dims);
  for (i = 0; i < v.length; i++) out.push(v[i]);
  return this.checked(out, name);
};

Env.prototype.checked = function (out, name) {
  for (var i = 0; i < out.length; i++) {
    if (typeof out[i] !== (name === 'MFString' ? 'string' : 'number')) this.problem(name + ': entry ' + i + ' is ' + typeof out[i]);
    if (name === 'MFInt32' && Math.floor(out[i]) !== out[i]) this.problem(name + ': entry ' + i + ' = ' + out[i] + ' is not an integer');
  }
  return out;
};

// A node with fields: { name: 'MFVec3f' | 'SFNode' }, values: { name: initial value }.
// Reading a field gives its MF value (or node); assigning name or set_name sets it. An
// untouchable node (a plain attribute's) records any use of its fields as a problem.
Env.prototype.node = function (type, fields, values, untouchable) {
  var env = this, state = {};
  Object.keys(fields).forEach(function (f) {
    state[f] = fields[f] === 'SFNode' ? (values && values[f]) || null : env.mf(fields[f], (values && values[f]) || []);
  });
  var target = { nodeType: type, state: state, fields: fields };
  return new Proxy(target, {
    get: function (t, k) {
      if (typeof k !== 'string') return undefined;
      if (k === '__node') return t;
      if (untouchable && k !== 'toString' && k !== 'valueOf') env.problem(type + '.' + k + ' read, but the node is plain');
      if (Object.prototype.hasOwnProperty.call(fields, k)) return state[k];
      if (/^set_/.test(k)) return undefined;
      if (k === 'toString' || k === 'valueOf') return function () {
        return type;
      };
      return undefined;
    },
    set: function (t, k, v) {
      var f = typeof k === 'string' ? k.replace(/^set_/, '') : k;
      if (untouchable) env.problem(type + '.' + String(k) + ' written, but the node is plain');
      if (!Object.prototype.hasOwnProperty.call(fields, f)) env.problem(type + ' has no field ' + String(k));
      if (fields[f] === 'SFNode') {
        if (v !== null && !(v && v.__node)) env.problem(type + '.' + f + ': assigned a non-node');
        state[f] = v;
      } else {
        var m = new env.MF[fields[f]]();
        env.fill(m, fields[f], env.flatten(v, fields[f]));
        state[f] = m;
      }
      return true;
    },
  });
};

// The flat numbers of a node's MF field (for reading results).
Env.prototype.values = function (node, field) {
  var st = node.__node.state;
  return this.flatten(st[field], node.__node.fields[field]);
};

// A vm context with the Script's globals: fields (name -> value), constructors, Browser.
Env.prototype.context = function () {
  var env = this, g = {};
  Object.keys(this.SF).forEach(function (n) {
    g[n] = env.SF[n];
  });
  Object.keys(this.MF).forEach(function (n) {
    g[n] = env.MF[n];
  });
  g.Browser = {
    print: function (s) {
      env.printed.push(String(s));
    },
  };
  g.print = g.Browser.print;
  if (this.xite) {
    g.console = {
      error: function () {},
      log: function () {},
      warn: function () {},
    };
  }
  return vm.createContext(g);
};

module.exports = { Env: Env, ApiError: ApiError, MF_TYPES: MF_TYPES };
