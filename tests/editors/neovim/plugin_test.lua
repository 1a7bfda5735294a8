-- End-to-end test of the Neovim plugin in editors/neovim (not raw start_client): filetype
-- detection, require('wrlc').setup{}, attachment on FileType, workspace/configuration answered
-- from the setup's settings, :WrlcEncodeAll and :WrlcDecodeAll, the folds and inlay hints of
-- the coded buffer against what the server gives, :WrlcInlayHints, :WrlcEncode / :WrlcDecode
-- on one node (on a second copy of the sample, single.wrl next to SCENE), and :help wrlc.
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
--   HELP      a directory holding a copy of the plugin's doc/ (its tags are made there)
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

-- A client's request_sync: a function before Neovim 0.11, a method since.
local function call_sync(client, ...)
  if vim.fn.has('nvim-0.11') == 1 then
    return client:request_sync(...)
  end
  return client.request_sync(...)
end

-- The faces of the first IndexedFaceSet of a plain scene's lines: its coordIndex's -1s, and
-- one more when the last face is not closed by one.
local function faces_of_first_mesh(lines)
  local text = table.concat(lines, '\n')
  local mesh = text:find('IndexedFaceSet {', 1, true)
  local open = mesh and text:find('coordIndex [', mesh, true)
  local close = open and text:find(']', open, true)
  if not close then
    return nil
  end
  local faces, open_face = 0, false
  for n in text:sub(open + #'coordIndex [', close - 1):gmatch('%-?%d+') do
    if n == '-1' then
      faces, open_face = faces + 1, false
    else
      open_face = true
    end
  end
  return faces + (open_face and 1 or 0)
end

local ok, err = pcall(function()
  local wrlc, plugin, scene = os.getenv('WRLC'), os.getenv('PLUGIN'), os.getenv('SCENE')
  local pos_bits = tonumber(os.getenv('POS_BITS'))
  local sample = vim.fn.readfile(scene)
  local polygons_of_first_mesh = faces_of_first_mesh(sample)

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

  -- Folds: every range the server gives for the coded buffer is a fold of the window, and a
  -- closed fold of a coded mesh shows the server's summary of it. Neovim 0.7 to 0.10 fold by
  -- the plugin's 'foldexpr', later ones by their own vim.lsp.foldexpr().
  local builtin_folding = vim.fn.has('nvim-0.11') == 1 and vim.lsp.foldexpr ~= nil
  -- Ranges that cross (a server's sibling nodes sharing a line) fold as siblings: the first
  -- ends before the second starts; one that starts on the line of an enclosing one nests.
  local levels, starts = require('wrlc.folding').layout({
    { startLine = 2, endLine = 5 },
    { startLine = 5, endLine = 8 },
    { startLine = 5, endLine = 6, collapsedText = 'inner' },
  })
  check(vim.deep_equal({ levels[1], levels[2], levels[4], levels[5], levels[6], levels[7], levels[8], levels[9] }, { 0, 1, 1, 2, 2, 1, 1, nil })
    and #starts[2] == 1 and #starts[5] == 2 and starts[5][2].text == 'inner' and starts[2][1].last == 4, 'crossing ranges fold as siblings, nested ones nest', { levels, starts })
  local folds = {}
  local r = call_sync(client, 'textDocument/foldingRange', { textDocument = { uri = uri } }, 10000, buf)
  for _, f in ipairs(r and r.result or {}) do
    if f.endLine > f.startLine then
      table.insert(folds, f)
    end
  end
  local mesh_fold
  for _, f in ipairs(folds) do
    local first = vim.api.nvim_buf_get_lines(buf, f.startLine, f.startLine + 1, false)[1] or ''
    if not mesh_fold and f.collapsedText and first:find('CodedIndexedFaceSet', 1, true) then
      mesh_fold = f
    end
  end
  check(mesh_fold ~= nil, 'the server folds the first coded mesh to a summary', folds)
  local want_expr = builtin_folding and 'v:lua.vim.lsp.foldexpr()' or "v:lua.require'wrlc.folding'.foldexpr(v:lnum)"
  check(vim.wo.foldmethod == 'expr' and vim.wo.foldexpr == want_expr, "the buffer's window folds by " .. want_expr, { vim.wo.foldmethod, vim.wo.foldexpr })
  if mesh_fold then
    local first, last = mesh_fold.startLine + 1, mesh_fold.endLine + 1
    check(vim.wait(10000, function() return vim.fn.foldlevel(first) > vim.fn.foldlevel(first - 1) end, 20), 'after the edit, the coded mesh gets its fold', { vim.fn.foldlevel(first - 1), vim.fn.foldlevel(first) })
    check(vim.fn.foldclosed(first) == -1, "folds start open ('foldlevel' 99)", vim.wo.foldlevel)
    -- zc on a range's first line closes the innermost fold there: the shortest range that
    -- starts on it. (Neovim 0.11's own foldexpr may end a fold a line later, where an inner one
    -- ends on the same line: only where it starts is checked there.)
    local shortest = {}
    for _, f in ipairs(folds) do
      shortest[f.startLine] = math.min(shortest[f.startLine] or f.endLine, f.endLine)
    end
    local wrong = {}
    for start, stop in pairs(shortest) do
      vim.api.nvim_win_set_cursor(0, { start + 1, 0 })
      local closed = pcall(vim.cmd, 'normal! zc')
      if not closed or vim.fn.foldclosed(start + 1) ~= start + 1 or (vim.fn.foldclosedend(start + 1) ~= stop + 1 and not builtin_folding) then
        table.insert(wrong, { server = { start + 1, stop + 1 }, closed = { vim.fn.foldclosed(start + 1), vim.fn.foldclosedend(start + 1) } })
      end
      vim.cmd('normal! zR')
    end
    check(#wrong == 0, 'zc on the first line of each server range closes that range (1-based lines)', wrong)
    vim.api.nvim_win_set_cursor(0, { first, 0 })
    vim.cmd('normal! zc')
    check(vim.fn.foldclosed(first) == first and vim.fn.foldclosedend(first) == last, 'zc on the coded mesh closes exactly its range', { vim.fn.foldclosed(first), vim.fn.foldclosedend(first), first, last })
    local text = vim.fn.foldtextresult(first)
    check(text:find(mesh_fold.collapsedText, 1, true) ~= nil, "the closed fold shows the server's summary", { text, mesh_fold.collapsedText })
    if not builtin_folding then
      check(text:find('geometry CodedIndexedFaceSet {', 1, true) == 5, 'after the first line as written', text)
    end
    check(text:find(polygons_of_first_mesh .. ' polygons', 1, true) ~= nil, 'the summary counts the polygons the sample gave the mesh (' .. polygons_of_first_mesh .. ')', text)
    vim.cmd('normal! zo')
    check(vim.fn.foldclosed(first) == -1, 'zo opens it again')
    -- A fold without a summary shows its first line (in Vim's own fold text, before 0.11).
    local plain_fold
    for _, f in ipairs(folds) do
      if not f.collapsedText and not plain_fold then
        plain_fold = f
      end
    end
    if check(plain_fold ~= nil, 'the server also has a fold without a summary', folds) then
      local line = plain_fold.startLine + 1
      vim.api.nvim_win_set_cursor(0, { line, 0 })
      vim.cmd('normal! zc')
      local plain_text = vim.fn.foldtextresult(line)
      local shows_line = plain_text:find(vim.trim(vim.fn.getline(line)), 1, true) ~= nil
      local vims = plain_text:find('^%+%-+ *' .. (shortest[plain_fold.startLine] - plain_fold.startLine + 1) .. ' lines: ') ~= nil
      check(shows_line and (builtin_folding or vims), 'a fold without a summary shows its first line', plain_text)
      vim.cmd('normal! zo')
    end
  end

  -- Inlay hints: the server's labels on its lines (virtual text before Neovim 0.10, Neovim's
  -- own inlay hints since); gone when turned off, back when on.
  local builtin_hints = vim.fn.has('nvim-0.10') == 1 and vim.lsp.inlay_hint ~= nil
  local count_lines = vim.api.nvim_buf_line_count(buf)
  local answer = call_sync(client, 'textDocument/inlayHint', {
    textDocument = { uri = uri },
    range = { start = { line = 0, character = 0 }, ['end'] = { line = count_lines, character = 0 } },
  }, 10000, buf)
  local hints = {}
  for _, h in ipairs(answer and answer.result or {}) do
    table.insert(hints, { h.position.line, h.label })
  end
  local ns = vim.api.nvim_get_namespaces()['wrlc_inlay_hints']
  -- The hints shown, as { line, label } in line order.
  local function hint_marks()
    local shown = {}
    if builtin_hints then
      if vim.lsp.inlay_hint.is_enabled({ bufnr = buf }) then
        for _, h in ipairs(vim.lsp.inlay_hint.get({ bufnr = buf })) do
          table.insert(shown, { h.inlay_hint.position.line, h.inlay_hint.label })
        end
      end
    else
      for _, m in ipairs(ns and vim.api.nvim_buf_get_extmarks(buf, ns, 0, -1, { details = true }) or {}) do
        local chunks = m[4].virt_text or {}
        table.insert(shown, { m[2], vim.trim(chunks[1] and chunks[1][1] or '') })
      end
    end
    table.sort(shown, function(a, b) return a[1] < b[1] end)
    return shown
  end
  check(#hints >= 3, 'the server gives inlay hints for the coded buffer', hints)
  check(vim.wait(10000, function() return vim.deep_equal(hint_marks(), hints) end, 20), "the inlay hints show the server's labels on its lines", { shown = hint_marks(), server = hints })
  local first_mesh_hint = hints[1] and hints[1][2] or ''
  check(first_mesh_hint:find(polygons_of_first_mesh .. ' polygons', 1, true) ~= nil, "the first mesh's hint states its polygons", first_mesh_hint)
  vim.cmd('WrlcInlayHints off')
  check(#hint_marks() == 0, ':WrlcInlayHints off removes them', hint_marks())
  vim.cmd('WrlcInlayHints toggle')
  check(vim.wait(10000, function() return vim.deep_equal(hint_marks(), hints) end, 20), ':WrlcInlayHints toggle shows them again', hint_marks())

  -- Decode all, and write the result to another file.
  vim.cmd('WrlcDecodeAll')
  local decoded = vim.wait(30000, function() return buffer_text(buf):find('CodedIndexedFaceSet', 1, true) == nil end, 20)
  check(decoded, ':WrlcDecodeAll decodes the buffer', notified)
  -- With no coded node left, the hints go, and so do the folds' summaries.
  check(vim.wait(10000, function() return #hint_marks() == 0 end, 20), 'after :WrlcDecodeAll no inlay hint is left', hint_marks())
  local summarized = function()
    for _, f in ipairs(require('wrlc.folding').ranges(buf) or {}) do
      if f.collapsedText and f.collapsedText:find('polygons', 1, true) then
        return true
      end
    end
    return false
  end
  check(vim.wait(10000, function() return not summarized() end, 20), 'after :WrlcDecodeAll no fold has a coded summary', require('wrlc.folding').ranges(buf))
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

  -- :help wrlc, from a copy of the plugin's doc/ whose tags :helptags makes.
  local help = os.getenv('HELP')
  vim.cmd('helptags ' .. vim.fn.fnameescape(help .. '/doc'))
  check(vim.fn.filereadable(help .. '/doc/tags') == 1, ':helptags writes the tags of doc/wrlc.txt')
  vim.opt.runtimepath:prepend(help)
  -- Opens the help at `tag`; true when its line holds *tag*.
  local function help_at(tag)
    local opened = pcall(vim.cmd, 'help ' .. tag)
    return opened and vim.bo.filetype == 'help' and vim.fn.expand('%:t') == 'wrlc.txt' and vim.api.nvim_get_current_line():find('*' .. tag .. '*', 1, true) ~= nil
  end
  check(help_at('wrlc'), ':help wrlc opens the plugin\'s help file at *wrlc*', vim.api.nvim_get_current_line())
  local missing = {}
  for _, tag in ipairs({ 'wrlc-setup', 'wrlc-commands', 'wrlc-settings', 'wrlc-folding', 'wrlc-inlay-hints' }) do
    if not help_at(tag) then
      table.insert(missing, tag)
    end
  end
  for name in pairs(vim.api.nvim_get_commands({})) do
    if name:sub(1, 4) == 'Wrlc' and not help_at(':' .. name) then
      table.insert(missing, ':' .. name)
    end
  end
  for option in pairs(wrlc_mod.config) do
    if not help_at('wrlc-option-' .. option) then
      table.insert(missing, 'wrlc-option-' .. option)
    end
  end
  check(#missing == 0, 'the help has a tag for each section, command and setup option', missing)
  vim.cmd('helpclose')

  vim.lsp.stop_client(client.id)
end)
if not ok then
  check(false, 'the script ran to its end', err)
end
finish()
