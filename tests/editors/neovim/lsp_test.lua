-- End-to-end test of `wrlc lsp` with a real client: headless Neovim 0.7.2.
--
-- Run by server/cli/tests/editor_neovim.rs as
--   nvim --headless -u NONE -i NONE -n -c "luafile lsp_test.lua"
-- with these environment variables:
--   WRLC    the wrlc binary
--   SCENE   a scene with one known mistake (written by the Rust test)
--   CORPUS  a corpus scene, CORPUS_COUNT the number of diagnostics `wrlc check` reports on it
--   OUT     where the corpus scene is saved after "Encode all" (the Rust test decodes it)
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
    out('FAILED: ' .. what .. (detail and (': ' .. vim.inspect(detail)) or ''))
  end
end
local function finish()
  out(string.format('%d passed, %d failed', passed, failed))
  io.stdout:flush()
  vim.cmd(failed == 0 and 'qall!' or 'cquit! 1')
end

local ok, err = pcall(function()
  local wrlc, scene = os.getenv('WRLC'), os.getenv('SCENE')
  local client_id = vim.lsp.start_client({
    name = 'wrlc',
    cmd = { wrlc, 'lsp' },
    root_dir = vim.fn.fnamemodify(scene, ':h'),
    flags = { debounce_text_changes = 10 },
  })
  check(client_id ~= nil, 'the server starts')
  local client = vim.lsp.get_client_by_id(client_id)

  vim.cmd('edit ' .. vim.fn.fnameescape(scene))
  local buf = vim.api.nvim_get_current_buf()
  vim.lsp.buf_attach_client(buf, client_id)
  check(vim.wait(10000, function() return client.initialized end, 20), 'the client is initialized')
  check(client.offset_encoding == 'utf-16', 'positions are UTF-16', client.offset_encoding)

  -- Diagnostics: exactly the one mistake of the scene, with its code and range.
  vim.wait(10000, function() return #vim.diagnostic.get(buf) > 0 end, 20)
  local diags = vim.diagnostic.get(buf)
  check(#diags == 1, 'one diagnostic on open', diags)
  if diags[1] then
    check(diags[1].code == 'value-count', 'its code is value-count', diags[1].code)
    check(diags[1].severity == vim.diagnostic.severity.ERROR, 'it is an error')
    check(diags[1].lnum == 5, 'it is on line 6', diags[1].lnum)
  end

  local uri = vim.uri_from_bufnr(buf)
  local function at(line, col)
    return { textDocument = { uri = uri }, position = { line = line, character = col } }
  end
  local function request(method, params)
    local resp, e = client.request_sync(method, params, 5000, buf)
    if not resp then return nil, e end
    return resp.result, resp.err
  end

  -- Hover on a field name (line 4: "  translation 1 2 3").
  local hover = request('textDocument/hover', at(3, 4))
  local text = hover and hover.contents and hover.contents.value or ''
  check(text:find('**translation** `SFVec3f` · exposedField · default `0 0 0`', 1, true) ~= nil, 'hover on a field', text)
  -- Hover on a USE name (line 11: "Group { children USE Wheel }").
  hover = request('textDocument/hover', at(10, 22))
  text = hover and hover.contents and hover.contents.value or ''
  check(text:find('USE **Wheel**: `Transform` node, defined at line 3', 1, true) ~= nil, 'hover on a USE name', text)

  -- Folding: the Transform (lines 3-10, 0-based 2-9) folds to the line before its brace.
  local folds = request('textDocument/foldingRange', { textDocument = { uri = uri } }) or {}
  local found_transform, found_points = false, false
  for _, f in ipairs(folds) do
    if f.startLine == 2 and f.endLine == 8 then found_transform = true end
    if f.collapsedText == '⟨4 points⟩' then found_points = true end
  end
  check(found_transform, 'folding range of the Transform', folds)
  check(found_points, 'a point array folds to ⟨4 points⟩', folds)

  -- Definition from the USE goes to the DEF name on line 3.
  local def = request('textDocument/definition', at(10, 22))
  local loc = def and (def.range and def or def[1])
  check(loc and loc.range.start.line == 2 and loc.range.start.character == 4, 'definition of USE Wheel', def)

  -- An edit through the buffer (incremental didChange): fix the mistake, diagnostics clear.
  vim.api.nvim_buf_set_text(buf, 5, 35, 5, 35, { ' 3' })
  local cleared = vim.wait(10000, function() return #vim.diagnostic.get(buf) == 0 end, 20)
  check(cleared, 'diagnostics clear after the fix', vim.diagnostic.get(buf))
  -- And a new mistake on a later line: a misspelled field.
  vim.api.nvim_buf_set_text(buf, 3, 2, 3, 13, { 'translatoin' })
  vim.wait(10000, function() return #vim.diagnostic.get(buf) > 0 end, 20)
  diags = vim.diagnostic.get(buf)
  check(#diags == 1 and diags[1].code == 'unknown-field' and diags[1].lnum == 3, 'a misspelled field is reported', diags)

  -- A corpus scene: the same diagnostics as `wrlc check`.
  local corpus = os.getenv('CORPUS')
  if corpus and corpus ~= '' then
    vim.cmd('edit ' .. vim.fn.fnameescape(corpus))
    local cbuf = vim.api.nvim_get_current_buf()
    vim.lsp.buf_attach_client(cbuf, client_id)
    local want = tonumber(os.getenv('CORPUS_COUNT'))
    vim.wait(20000, function() return #vim.diagnostic.get(cbuf) >= want end, 20)
    check(#vim.diagnostic.get(cbuf) == want, 'corpus scene: as many diagnostics as wrlc check (' .. want .. ')', #vim.diagnostic.get(cbuf))

    -- Hover on its first IndexedFaceSet: the paper's Table 1 row.
    local curi = vim.uri_from_bufnr(cbuf)
    local line, col
    for i, l in ipairs(vim.api.nvim_buf_get_lines(cbuf, 0, -1, false)) do
      local c = l:find('IndexedFaceSet', 1, true)
      if c then line, col = i - 1, c + 1 break end
    end
    check(line ~= nil, 'corpus scene: it has an IndexedFaceSet')
    local params = { textDocument = { uri = curi }, position = { line = line, character = col } }
    local h = client.request_sync('textDocument/hover', params, 10000, cbuf)
    local htext = h and h.result and h.result.contents and h.result.contents.value or ''
    check(htext:find('**Table 1**', 1, true) ~= nil, 'corpus scene: hover on the mesh shows its Table 1 row', htext:sub(1, 300))

    -- "Encode all": apply its edit, then save the buffer under OUT.
    local r = client.request_sync('textDocument/codeAction', {
      textDocument = { uri = curi },
      range = { start = params.position, ['end'] = params.position },
      context = { diagnostics = {} },
    }, 20000, cbuf)
    local encode_all
    for _, a in ipairs(r and r.result or {}) do
      if a.title == 'Encode all' then encode_all = a end
    end
    -- For big documents the server sends the edit on codeAction/resolve, as Neovim's own
    -- vim.lsp.buf.code_action() asks for it.
    if encode_all and encode_all.edit == nil and encode_all.data ~= nil then
      local res = client.request_sync('codeAction/resolve', encode_all, 60000, cbuf)
      encode_all = res and res.result or encode_all
    end
    check(encode_all ~= nil and encode_all.edit ~= nil, 'corpus scene: an Encode all action with an edit', r and r.result)
    if encode_all and encode_all.edit then
      vim.lsp.util.apply_workspace_edit(encode_all.edit, client.offset_encoding)
      local coded = table.concat(vim.api.nvim_buf_get_lines(cbuf, 0, -1, false), '\n')
      check(coded:find('CodedIndexedFaceSet', 1, true) ~= nil, 'corpus scene: the buffer now has coded meshes')
      vim.cmd('saveas! ' .. vim.fn.fnameescape(os.getenv('OUT')))
      check(vim.fn.filereadable(os.getenv('OUT')) == 1, 'corpus scene: saved')
    end
  end

  vim.lsp.stop_client(client_id)
end)
if not ok then
  check(false, 'the script ran to its end', err)
end
finish()
