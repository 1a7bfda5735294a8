-- Folds from the server's folding ranges. Neovim 0.11 and later fold from LSP themselves
-- (vim.lsp.foldexpr, vim.lsp.foldtext); before, this module asks for textDocument/foldingRange
-- on attach and after changes, keeps the ranges per buffer, and feeds 'foldexpr' from them. A
-- closed fold shows its first line and the server's `collapsedText` (the summary of a coded
-- node, such as ⟨323 polygons · 289 points · 13 bits⟩), or Vim's usual fold text without one.

local compat = require('wrlc.compat')

local M = {}

local EXPR = "v:lua.require'wrlc.folding'.foldexpr(v:lnum)"
local TEXT = "v:lua.require'wrlc.folding'.foldtext()"
local BUILTIN_EXPR = 'v:lua.vim.lsp.foldexpr()'
local BUILTIN_TEXT = 'v:lua.vim.lsp.foldtext()'

-- By buffer: `levels` (fold level of each 0-based line), `starts` (the folds beginning on a
-- line, outermost first), the refresh timer, and the windows already set up.
local buffers = {}

--- The folds of `ranges` (LSP FoldingRange, 0-based lines), nested: a range that crosses the
--- end of an enclosing one is kept and the enclosing one cut short, as 'foldexpr' can only
--- describe nested folds. Returns `levels` and `starts` by 0-based line.
function M.layout(ranges)
  local sorted = {}
  for _, r in ipairs(ranges or {}) do
    if type(r.startLine) == 'number' and type(r.endLine) == 'number' and r.endLine > r.startLine then
      local text = r.collapsedText
      table.insert(sorted, { first = r.startLine, last = r.endLine, text = type(text) == 'string' and text or nil })
    end
  end
  table.sort(sorted, function(a, b)
    if a.first ~= b.first then
      return a.first < b.first
    end
    return a.last > b.last
  end)
  local open = {}
  for _, r in ipairs(sorted) do
    while #open > 0 and (open[#open].last < r.first or open[#open].last < r.last) do
      local top = table.remove(open)
      if top.last >= r.first then
        top.last = r.first - 1
      end
    end
    table.insert(open, r)
  end
  -- Level changes by line, then their running sum.
  local change, starts, last_line = {}, {}, -1
  for _, r in ipairs(sorted) do
    if r.last > r.first then
      change[r.first] = (change[r.first] or 0) + 1
      change[r.last + 1] = (change[r.last + 1] or 0) - 1
      starts[r.first] = starts[r.first] or {}
      table.insert(starts[r.first], r)
      last_line = math.max(last_line, r.last)
    end
  end
  local levels, level = {}, 0
  for line = 0, last_line do
    level = level + (change[line] or 0)
    levels[line] = level
  end
  return levels, starts
end

--- 'foldexpr': the level of line `lnum` (1-based) of the current buffer; '>N' where a fold
--- starts, so that neighbouring folds of one level stay apart.
function M.foldexpr(lnum)
  local b = buffers[vim.api.nvim_get_current_buf()]
  if not b then
    return 0
  end
  local line = (lnum or vim.v.lnum) - 1
  local level = b.levels[line] or 0
  if b.starts[line] then
    return '>' .. level
  end
  return level
end

-- The range a closed fold stands for: the one starting on its first line that ends on its
-- last, else the one of its level.
local function range_of_fold(b, first, last, level)
  local candidates = b.starts[first] or {}
  for _, r in ipairs(candidates) do
    if r.last == last then
      return r
    end
  end
  -- The folds starting on a line are its outermost first; the line's level is the deepest.
  local depth = (b.levels[first] or #candidates) - #candidates
  return candidates[level - depth]
end

--- 'foldtext': the fold's first line and the server's summary of what it hides, or Vim's
--- usual fold text for a fold without one.
function M.foldtext()
  local b = buffers[vim.api.nvim_get_current_buf()]
  local r = b and range_of_fold(b, vim.v.foldstart - 1, vim.v.foldend - 1, vim.v.foldlevel)
  if not r or not r.text then
    return vim.fn.foldtext()
  end
  local first = vim.fn.getline(vim.v.foldstart):gsub('\t', string.rep(' ', vim.bo.tabstop)):gsub('%s+$', '')
  return first .. ' ' .. r.text
end

--- The folding ranges last received for a buffer (nil before the first answer).
function M.ranges(bufnr)
  local b = buffers[bufnr]
  return b and b.ranges or nil
end

-- Makes Vim compute the folds of the buffer's windows again (setting 'foldmethod' does, and
-- keeps which folds are open).
local function update_windows(bufnr)
  for _, win in ipairs(compat.windows_of(bufnr)) do
    if vim.wo[win].foldexpr == EXPR then
      vim.api.nvim_win_call(win, function()
        vim.opt_local.foldmethod = 'expr'
      end)
    end
  end
end

local function request(client, bufnr)
  local b = buffers[bufnr]
  if not b then
    return
  end
  b.sent = b.sent + 1
  local seq = b.sent
  local params = { textDocument = { uri = vim.uri_from_bufnr(bufnr) } }
  compat.call(client, 'request', 'textDocument/foldingRange', params, function(err, result)
    -- An answer to an older request than the last one applied, or an error: the folds stay.
    if err or type(result) ~= 'table' or buffers[bufnr] ~= b or seq < b.applied then
      return
    end
    b.applied = seq
    b.ranges = result
    b.levels, b.starts = M.layout(result)
    update_windows(bufnr)
  end, bufnr)
end

-- Sets up a window showing the buffer: its fold options, and 'foldlevel' the first time.
local function use_in_window(win, bufnr, config)
  local b = buffers[bufnr]
  local builtin = compat.builtin_folding()
  vim.api.nvim_win_call(win, function()
    vim.opt_local.foldmethod = 'expr'
    if builtin then
      vim.opt_local.foldexpr = BUILTIN_EXPR
      if type(vim.lsp.foldtext) == 'function' then
        vim.opt_local.foldtext = BUILTIN_TEXT
      end
    else
      vim.opt_local.foldexpr = EXPR
      vim.opt_local.foldtext = TEXT
    end
    if b and not b.windows[win] and config.fold_level then
      vim.opt_local.foldlevel = config.fold_level
    end
  end)
  if b then
    b.windows[win] = true
  end
end

--- Folds a buffer the client is attached to (the client initialized): with Neovim's own LSP
--- folding where it has one, else from ranges asked for now and again after each change
--- (`config.refresh_delay` ms after the last one).
function M.attach(client, bufnr, config)
  if buffers[bufnr] then
    return
  end
  local b = { levels = {}, starts = {}, ranges = nil, windows = {}, sent = 0, applied = 0 }
  buffers[bufnr] = b
  if not compat.builtin_folding() then
    b.refresh = compat.debounced(config.refresh_delay, function()
      if vim.api.nvim_buf_is_valid(bufnr) and not compat.call(client, 'is_stopped') then
        request(client, bufnr)
      end
    end)
    vim.api.nvim_buf_attach(bufnr, false, {
      on_lines = function()
        if buffers[bufnr] ~= b then
          return true -- detached: stop listening
        end
        b.refresh.start()
      end,
      on_detach = function()
        M.detach(bufnr)
      end,
    })
    request(client, bufnr)
  end
  for _, win in ipairs(compat.windows_of(bufnr)) do
    use_in_window(win, bufnr, config)
  end
  vim.api.nvim_create_autocmd('BufWinEnter', {
    group = vim.api.nvim_create_augroup('wrlc_folding_' .. bufnr, { clear = true }),
    buffer = bufnr,
    callback = function()
      if buffers[bufnr] == b then
        use_in_window(vim.api.nvim_get_current_win(), bufnr, config)
      end
    end,
  })
end

--- Forgets a buffer's folds (its server stopped, or the buffer was unloaded).
function M.detach(bufnr)
  local b = buffers[bufnr]
  if not b then
    return
  end
  buffers[bufnr] = nil
  if b.refresh then
    b.refresh.close()
  end
  pcall(vim.api.nvim_del_augroup_by_name, 'wrlc_folding_' .. bufnr)
end

return M
