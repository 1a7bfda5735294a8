-- End-to-end test of the Neovim plugin in editors/neovim (not raw start_client): filetype
-- detection, require('wrlc').setup{}, attachment on FileType, workspace/configuration answered
-- from the setup's settings, :WrlcEncodeAll and :WrlcDecodeAll.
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

local ok, err = pcall(function()
  local wrlc, plugin, scene = os.getenv('WRLC'), os.getenv('PLUGIN'), os.getenv('SCENE')
  local pos_bits = tonumber(os.getenv('POS_BITS'))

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
