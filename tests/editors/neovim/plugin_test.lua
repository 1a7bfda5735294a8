-- End-to-end test of the Neovim plugin in editors/neovim (not raw start_client): filetype
-- detection, require('wrlc').setup{}, attachment on FileType, workspace/configuration answered
-- from the setup's settings, :WrlcEncodeAll and :WrlcDecodeAll, and :WrlcEncode / :WrlcDecode
-- on one node (on a second copy of the sample, single.wrl next to SCENE).
--
-- Run by server/cli/tests/editor_packages.rs as
--   nvim --headless -u NONE -i NONE -n -c "luafile plugin_test.lua"
-- with these environment variables:
--   WRLC      the wrlc binary
--   PLUGIN    the plugin's directory (editors/neovim)
--   SCENE     a copy of samples/sample.wrl; it is coded and written back in place
--   DECODED   where the buffer is written after :WrlcDecodeAll
--   POS_BITS  the posBits setting given to setup()
--   X3DV      a path ending in .x3dv that does not exist yet
-- Prints one line per check and "N passed, N failed"; exits with 1 when any check failed.

local passed, failed = 0, 0
local function out(line)
  io.stdout:write(line .. '\n')
end
local function check(ok, what, detail)
  if ok then
    passed = passed + 1
    out('ok: ' .. what)
  else
    failed = failed + 1
    out('FAILED: ' .. what .. (detail ~= nil and (': ' .. vim.inspect(detail)) or ''))
  end
  return ok
end
local function finish()
  out(string.format('%d passed, %d failed', passed, failed))
  io.stdout:flush()
  vim.cmd(failed == 0 and 'qall!' or 'cquit! 1')
end

-- Every publishDiagnostics, by URI, in order.
local published = {}
local default_publish = vim.lsp.handlers['textDocument/publishDiagnostics']
vim.lsp.handlers['textDocument/publishDiagnostics'] = function(err, result, ctx, config)
  if result and result.uri then
    published[result.uri] = published[result.uri] or {}
    table.insert(published[result.uri], result.diagnostics or {})
  end
  return default_publish(err, result, ctx, config)
end
-- Errors reported through vim.notify (the plugin's command failures).
local notified = {}
vim.notify = function(msg, level)
  table.insert(notified, { msg = msg, level = level })
end

local function buffer_text(buf)
  return table.concat(vim.api.nvim_buf_get_lines(buf, 0, -1, false), '\n')
end

local function count(uri)
  return #(published[uri] or {})
end

-- How many times `needle` occurs in `text` (plainly).
local function occurrences(text, needle)
  local n, from = 0, 1
  while true do
    local i = text:find(needle, from, true)
    if not i then
      return n
    end
    n, from = n + 1, i + #needle
  end
end

-- The first line (1-based) of a buffer holding `needle`.
local function line_of(buf, needle)
  for i, line in ipairs(vim.api.nvim_buf_get_lines(buf, 0, -1, false)) do
    if line:find(needle, 1, true) then
      return i
    end
  end
  return nil
end

local ok, err = pcall(function()
  local wrlc, plugin, scene = os.getenv('WRLC'), os.getenv('PLUGIN'), os.getenv('SCENE')
  local pos_bits = tonumber(os.getenv('POS_BITS'))
  local sample = vim.fn.readfile(scene)

  vim.opt.runtimepath:prepend(plugin)
  vim.cmd('filetype on')
  vim.cmd('runtime! plugin/wrlc.lua')
  check(vim.fn.exists(':WrlcEncodeAll') == 2, 'plugin/wrlc.lua defines :WrlcEncodeAll')

  require('wrlc').setup({ cmd = { wrlc, 'lsp' }, settings = { posBits = pos_bits } })
  check(vim.fn.exists(':WrlcDecodeAll') == 2, 'setup() defines :WrlcDecodeAll')

  vim.cmd('edit ' .. vim.fn.fnameescape(scene))
  local buf = vim.api.nvim_get_current_buf()
  local uri = vim.uri_from_bufnr(buf)
  check(vim.bo[buf].filetype == 'vrml', 'a .wrl buffer has filetype vrml', vim.bo[buf].filetype)

  local wrlc_mod = require('wrlc')
  check(vim.wait(10000, function() return wrlc_mod.client(buf) ~= nil end, 20), 'the plugin attaches the server on FileType')
  local client = wrlc_mod.client(buf)
  if not client then
    return
  end
  check(vim.wait(10000, function() return client.initialized end, 20), 'the client is initialized')
  local caps = client.server_capabilities or {}
  local commands = (caps.executeCommandProvider or {}).commands or {}
  check(vim.tbl_contains(commands, 'wrlc.encodeAll') and vim.tbl_contains(commands, 'wrlc.decodeAll'), 'the server offers wrlc.encodeAll and wrlc.decodeAll', commands)
  check(vim.wait(20000, function() return count(uri) > 0 end, 20), 'diagnostics are published on open')
  local errors = vim.diagnostic.get(buf, { severity = vim.diagnostic.severity.ERROR })
  check(#errors == 0, 'the sample has no error', errors)
  check(not buffer_text(buf):find('CodedIndexedFaceSet', 1, true), 'the sample starts uncoded')

  -- Encode all: the server's workspace/applyEdit changes the buffer.
  vim.cmd('WrlcEncodeAll')
  local coded = vim.wait(30000, function() return buffer_text(buf):find('CodedIndexedFaceSet', 1, true) ~= nil end, 20)
  check(coded, ':WrlcEncodeAll codes the meshes in the buffer', notified)
  check(vim.bo[buf].modified, 'the buffer is modified')

  -- Save: the server decodes every coded node on save and reports any that does not decode.
  local before = count(uri)
  vim.cmd('write')
  vim.wait(10000, function() return count(uri) > before end, 20)
  check(count(uri) > before, 'diagnostics are published after the save')
  local problems = {}
  for _, d in ipairs(vim.diagnostic.get(buf)) do
    if d.code == 'coded-decode' or d.severity == vim.diagnostic.severity.ERROR then
      table.insert(problems, d)
    end
  end
  check(#problems == 0, 'the coded buffer decodes on save (no coded-decode, no error)', problems)

  -- Decode all, and write the result to another file.
  vim.cmd('WrlcDecodeAll')
  local decoded = vim.wait(30000, function() return buffer_text(buf):find('CodedIndexedFaceSet', 1, true) == nil end, 20)
  check(decoded, ':WrlcDecodeAll decodes the buffer', notified)
  vim.cmd('write! ' .. vim.fn.fnameescape(os.getenv('DECODED')))

  -- A command the buffer has nothing for fails with a message instead of an edit.
  local n = #notified
  vim.cmd('WrlcDecodeAll')
  vim.wait(10000, function() return #notified > n end, 20)
  check(#notified > n and tostring(notified[#notified].msg):find('no coded node', 1, true) ~= nil, 'decoding a plain buffer reports that it has no coded node', notified)

  -- :WrlcEncode / :WrlcDecode on one node, in a second copy of the sample (the first one was
  -- written coded by Encode all, which the Rust test compares with `wrlc encode`).
  local single = vim.fn.fnamemodify(scene, ':h') .. '/single.wrl'
  vim.fn.writefile(sample, single)
  vim.cmd('edit ' .. vim.fn.fnameescape(single))
  local sbuf = vim.api.nvim_get_current_buf()
  local suri = vim.uri_from_bufnr(sbuf)
  check(vim.wait(10000, function() return wrlc_mod.client(sbuf) ~= nil end, 20) and wrlc_mod.client(sbuf).id == client.id, 'the second copy shares the client')
  check(vim.wait(20000, function() return count(suri) > 0 end, 20), 'diagnostics are published for the second copy')
  check(vim.tbl_contains(commands, 'wrlc.encode') and vim.tbl_contains(commands, 'wrlc.decode'), 'the server offers wrlc.encode and wrlc.decode', commands)
  -- The executeCommand requests the plugin sends.
  local sent = {}
  local request = client.request
  client.request = function(...)
    local args = { ... }
    if args[1] == client then
      table.remove(args, 1)
    end
    if args[1] == 'workspace/executeCommand' then
      table.insert(sent, vim.deepcopy(args[2]))
    end
    return request(...)
  end
  -- Meshes as the sample writes them (`geometry IndexedFaceSet {`), not the coded PROTO's body.
  local plain = function() return occurrences(buffer_text(sbuf), 'geometry IndexedFaceSet {') end
  local coded_count = function() return occurrences(buffer_text(sbuf), 'CodedIndexedFaceSet {') end
  local plain0, coded0 = plain(), coded_count()
  check(plain0 >= 2 and coded0 == 0, 'the second copy starts with plain meshes', { plain = plain0, coded = coded0 })
  local mesh = line_of(sbuf, 'geometry IndexedFaceSet {')
  local mesh_text = vim.api.nvim_buf_get_lines(sbuf, mesh - 1, mesh, false)[1]

  -- A line range: the first line's start to the end of the last; one mesh is coded.
  vim.cmd(mesh .. 'WrlcEncode')
  vim.wait(30000, function() return coded_count() > coded0 end, 20)
  check(sent[1] ~= nil and sent[1].command == 'wrlc.encode', ':WrlcEncode sends wrlc.encode', sent)
  check(vim.deep_equal(sent[1] and sent[1].arguments, { suri, { start = { line = mesh - 1, character = 0 }, ['end'] = { line = mesh - 1, character = #mesh_text } } }), ':WrlcEncode on a line sends [uri, the whole line]', sent[1])
  vim.wait(500, function() return false end, 50) -- anything more would show now
  check(coded_count() == coded0 + 1, ':WrlcEncode on the line of one IndexedFaceSet codes exactly one node', { coded = coded_count(), notified = notified })
  check(plain() == plain0 - 1, 'the other meshes stay plain', plain())
  check(occurrences(buffer_text(sbuf), 'CodedPositionInterpolator {') == 0, 'the PositionInterpolator (which Encode all codes) stays plain')

  -- No range: the cursor, as an empty range; the coded node is decoded.
  local coded_line = line_of(sbuf, 'CodedIndexedFaceSet {')
  local coded_text = vim.api.nvim_buf_get_lines(sbuf, coded_line - 1, coded_line, false)[1]
  local col = coded_text:find('Coded', 1, true) + 1
  vim.api.nvim_win_set_cursor(0, { coded_line, col })
  vim.cmd('WrlcDecode')
  vim.wait(30000, function() return coded_count() == coded0 end, 20)
  local at = { line = coded_line - 1, character = col }
  check(sent[2] ~= nil and sent[2].command == 'wrlc.decode' and vim.deep_equal(sent[2].arguments, { suri, { start = at, ['end'] = at } }), ':WrlcDecode without a range sends [uri, the cursor as an empty range]', sent[2])
  check(coded_count() == coded0 and plain() == plain0, ':WrlcDecode at the cursor brings the mesh back', { plain = plain(), coded = coded_count(), notified = notified })

  -- Nothing coded on the first line: an error message, no edit.
  local n2 = #notified
  vim.cmd('1WrlcDecode')
  vim.wait(10000, function() return #notified > n2 end, 20)
  check(#notified > n2 and tostring(notified[#notified].msg):find('no coded node in the range', 1, true) ~= nil, ':WrlcDecode where there is no coded node reports it', notified)
  client.request = request

  -- An X3D classic file gets the filetype too, and the same server.
  vim.cmd('edit ' .. vim.fn.fnameescape(os.getenv('X3DV')))
  local xbuf = vim.api.nvim_get_current_buf()
  check(vim.bo[xbuf].filetype == 'vrml', 'a .x3dv buffer has filetype vrml', vim.bo[xbuf].filetype)
  check(vim.wait(5000, function() return wrlc_mod.client(xbuf) ~= nil end, 20) and wrlc_mod.client(xbuf).id == client.id, 'the .x3dv buffer shares the client')

  vim.lsp.stop_client(client.id)
end)
if not ok then
  check(false, 'the script ran to its end', err)
end
finish()
