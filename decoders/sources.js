// Which source files make up each decoder Script, in order. Shared by build.mjs and the tests,
// so that the tests run exactly the code that goes into dist/.
'use strict';
var fs = require('fs');
var path = require('path');

var SRC = path.join(__dirname, 'src');

// Every Script begins with the same files (reading MF fields and reporting errors, the number
// rules), which build.mjs minifies to the same text in each, so that gzip stores them about
// once in a file with several Scripts.
// The CodedIndexedFaceSet decoders: the shared files, the core, then mesh-script.js. Two
// Scripts: the one for versions 1 and 2 (mesh.js, and mesh-v2.js in place of version 3's
// unpacking), which a coded file carries unless it has a version 3 node; and the one for
// versions 1 to 3 (the entropy decoder entropy.js and mesh-data.js too), which files with
// version 3 nodes carry.
function meshFiles(version3) {
  var core = version3 ? ['entropy.js', 'mesh-data.js', 'mesh.js'] : ['mesh.js', 'mesh-v2.js'];
  return ['shared-script.js', 'numbers.js'].concat(core, ['mesh-script.js']);
}

// Both interpolators: one text (the Script tells the types apart by its fields). Two, as for
// the mesh: version 1 (interp-v1.js in place of version 3's unpacking), which a coded file
// carries unless it has a version 3 interpolator, and versions 1 and 3 (entropy.js and
// interp-data.js too).
function interpolatorFiles(version3) {
  var core = version3 ? ['entropy.js', 'keys.js', 'interp-data.js'] : ['keys.js', 'interp-v1.js'];
  return ['shared-script.js', 'numbers.js'].concat(core, ['interpolators.js', 'interp-script.js']);
}

// The CodedPointSet: version 3 only, so one Script, with the range decoder and the vector
// sections of the version 3 interpolators (interp-data.js).
function pointFiles() {
  return ['shared-script.js', 'numbers.js', 'entropy.js', 'keys.js', 'interp-data.js', 'points.js', 'points-script.js'];
}

// The Scripts, by the name of their dist/ file: the coded type each decodes and its files.
var SCRIPTS = {
  CodedIndexedFaceSet: { type: 'CodedIndexedFaceSet', files: meshFiles.bind(null, false) },
  CodedPositionInterpolator: { type: 'CodedPositionInterpolator', files: interpolatorFiles.bind(null, false) },
  CodedOrientationInterpolator: { type: 'CodedOrientationInterpolator', files: interpolatorFiles.bind(null, false) },
  'CodedIndexedFaceSet-v3': { type: 'CodedIndexedFaceSet', files: meshFiles.bind(null, true) },
  'CodedPositionInterpolator-v3': { type: 'CodedPositionInterpolator', files: interpolatorFiles.bind(null, true) },
  'CodedOrientationInterpolator-v3': { type: 'CodedOrientationInterpolator', files: interpolatorFiles.bind(null, true) },
  CodedPointSet: { type: 'CodedPointSet', files: pointFiles },
};

// The three Scripts of the size budget (one for each coded type).
var BUDGETED = ['CodedIndexedFaceSet', 'CodedPositionInterpolator', 'CodedOrientationInterpolator'];

// The Scripts that decode a type, and the core files the vector tests call for it (the
// largest set: it reads every version).
var TYPES = {
  CodedIndexedFaceSet: function () {
    return meshFiles(true);
  },
  CodedPositionInterpolator: function () {
    return interpolatorFiles(true);
  },
  CodedOrientationInterpolator: function () {
    return interpolatorFiles(true);
  },
  CodedPointSet: pointFiles,
};
function scriptsOf(type) {
  return Object.keys(SCRIPTS).filter(function (n) {
    return SCRIPTS[n].type === type;
  });
}

// The core decoder files of a type (without its Script glue): what the vector tests call.
function coreFiles(type) {
  return TYPES[type]().filter(function (n) {
    return !/-script\.js$/.test(n);
  });
}

// The files of a Script (or of a type's core) that do not exist (yet).
function missing(name) {
  return (SCRIPTS[name] ? SCRIPTS[name].files() : TYPES[name]()).filter(function (n) {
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

module.exports = {
  SRC: SRC, TYPES: TYPES, SCRIPTS: SCRIPTS, BUDGETED: BUDGETED, names: Object.keys(TYPES), scripts: Object.keys(SCRIPTS), scriptsOf: scriptsOf,
  files: function (n) { return SCRIPTS[n].files(); }, coreFiles: coreFiles, missing: missing, concat: concat, enclosed: enclosed,
};
