// Which source files make up each decoder Script, in order. Shared by build.mjs and the tests,
// so that the tests run exactly the code that goes into dist/.
'use strict';
var fs = require('fs');
var path = require('path');

var SRC = path.join(__dirname, 'src');

// The CodedIndexedFaceSet decoder: numbers.js, the entropy decoder of version 3 (entropy.js),
// then mesh.js and mesh-*.js in name order, then the Scripts' shared glue shared-script.js and
// mesh-script.js.
function meshFiles() {
  var names = fs.existsSync(SRC) ? fs.readdirSync(SRC) : [];
  var core = names.filter(function (n) {
    return /^mesh(-.*)?\.js$/.test(n) && n !== 'mesh-script.js';
  }).sort();
  return ['numbers.js', 'entropy.js'].concat(core, ['shared-script.js', 'mesh-script.js']);
}

// Both interpolators: one text (the Script tells the types apart by its fields).
function interpolatorFiles() {
  return ['numbers.js', 'keys.js', 'interpolators.js', 'shared-script.js', 'interp-script.js'];
}

var TYPES = {
  CodedIndexedFaceSet: meshFiles,
  CodedPositionInterpolator: interpolatorFiles,
  CodedOrientationInterpolator: interpolatorFiles,
};

// The core decoder files of a type (without its Script glue): what the vector tests call.
function coreFiles(type) {
  return TYPES[type]().filter(function (n) {
    return !/-script\.js$/.test(n);
  });
}

// The files of a type that do not exist (yet).
function missing(type) {
  return TYPES[type]().filter(function (n) {
    return !fs.existsSync(path.join(SRC, n));
  });
}

// The files joined into one script text.
function concat(files) {
  return files.map(function (n) {
    return fs.readFileSync(path.join(SRC, n), 'utf8');
  }).join('\n');
}

// The files joined inside a function, evaluating to an object of the named top-level functions.
// This is how browsers run a Script (X_ITE evaluates it inside a function), and it keeps the
// top-level names local: global names of a Node vm context are slow.
function enclosed(files, names) {
  return '(function () {\n' + concat(files) + '\nreturn {' + names.map(function (n) {
    return JSON.stringify(n) + ': typeof ' + n + " === 'undefined' ? undefined : " + n;
  }).join(', ') + '};\n})()';
}

module.exports = { SRC: SRC, TYPES: TYPES, names: Object.keys(TYPES), files: function (t) { return TYPES[t](); }, coreFiles: coreFiles, missing: missing, concat: concat, enclosed: enclosed };
