-- The server's inlay hints: after a coded node's type name, what it decodes to (such as
-- ⟨17 keys · 12 bits⟩). Neovim 0.10 and later show LSP inlay hints themselves
-- (vim.lsp.inlay_hint); before, this module asks for textDocument/inlayHint on attach, after
-- changes and on scrolling, and shows the answers as virtual text: at the end of the line
-- (Neovim 0.7 to 0.9 cannot put it inside a line), in the highlight group WrlcInlayHint.

local compat = require('wrlc.compat')

local M = {}

M.namespace = vim.api.nvim_create_namespace('wrlc_inlay_hints')

-- Buffers up to this many lines are asked for whole; bigger ones for the lines their windows
-- show, again when they scroll.
M.whole_buffer_lines = 2000

-- Whether hints are shown (setup's `inlay_hints`, then :WrlcInlayHints).
M.enabled = true

-- By buffer: its client, the refresh timer, and the last request sent and applied.
local buffers = {}

-- Linked again after a colorscheme, which clears the highlight groups.
local function link_highlight()
  vim.cmd('highlight default link WrlcInlayHint Comment')
end
link_highlight()
vim.api.nvim_create_autocmd('ColorScheme', {
  group = vim.api.nvim_create_augroup('wrlc_inlay_hint_highlight', { clear = true }),
  callback = link_highlight,
})

local function clear(bufnr)
  if vim.api.nvim_buf_is_valid(bufnr) then
    vim.api.nvim_buf_clear_namespace(bufnr, M.namespace, 0, -1)
  end
end

-- The 0-based lines to ask hints for: the whole buffer when it is small, else from the first
-- line to the last shown in any of its windows (nil when none shows it).
local function lines_wanted(bufnr)
  local count = vim.api.nvim_buf_line_count(bufnr)
  if count <= M.whole_buffer_lines then
    return 0, count - 1
  end
  local first, last
  for _, win in ipairs(compat.windows_of(bufnr)) do
    local top, bottom = unpack(vim.api.nvim_win_call(win, function()
      return { vim.fn.line('w0'), vim.fn.line('w$') }
    end))
    first = math.min(first or top - 1, top - 1)
    last = math.max(last or bottom - 1, bottom - 1)
  end
  return first, last
end

local function label_text(label)
  if type(label) == 'string' then
    return label
  end
  local parts = {}
  for _, part in ipairs(label or {}) do
    table.insert(parts, part.value or '')
  end
  return table.concat(parts)
end

-- The byte column of an LSP position's character on `text`, in the client's encoding.
local function byte_column(text, character, encoding)
  if encoding == 'utf-8' or encoding == 'utf8' then
    return math.min(character, #text)
  end
  local ok, byte = pcall(vim.str_byteindex, text, character, encoding ~= 'utf-32' and encoding ~= 'utf32')
  return ok and byte or #text
end

local function show(bufnr, hints, encoding)
  clear(bufnr)
  local inline = compat.inline_virtual_text()
  local count = vim.api.nvim_buf_line_count(bufnr)
  for _, hint in ipairs(hints) do
    local row = hint.position and hint.position.line
    if type(row) == 'number' and row < count then
      local text = vim.api.nvim_buf_get_lines(bufnr, row, row + 1, false)[1] or ''
      local label = label_text(hint.label)
      if inline then
        label = (hint.paddingLeft and ' ' or '') .. label .. (hint.paddingRight and ' ' or '')
      else
        label = ' ' .. label -- apart from the line's text
      end
      vim.api.nvim_buf_set_extmark(bufnr, M.namespace, row, byte_column(text, hint.position.character or 0, encoding), {
        virt_text = { { label, 'WrlcInlayHint' } },
        virt_text_pos = inline and 'inline' or 'eol',
        hl_mode = 'combine',
      })
    end
  end
end

local function request(bufnr)
  local b = buffers[bufnr]
  if not b or not M.enabled or not vim.api.nvim_buf_is_valid(bufnr) or compat.call(b.client, 'is_stopped') then
    return
  end
  local first, last = lines_wanted(bufnr)
  if first == nil then
    return
  end
  b.sent = b.sent + 1
  local seq = b.sent
  local params = {
    textDocument = { uri = vim.uri_from_bufnr(bufnr) },
    -- To the start of the line after the last: hints at the very end of the last line too.
    range = { start = { line = first, character = 0 }, ['end'] = { line = last + 1, character = 0 } },
  }
  compat.call(b.client, 'request', 'textDocument/inlayHint', params, function(err, result)
    if err or buffers[bufnr] ~= b or seq < b.applied or not M.enabled then
      return
    end
    b.applied = seq
    show(bufnr, type(result) == 'table' and result or {}, b.client.offset_encoding)
  end, bufnr)
end

local function apply(bufnr)
  if compat.builtin_inlay_hints() then
    vim.lsp.inlay_hint.enable(M.enabled, { bufnr = bufnr })
  elseif M.enabled then
    request(bufnr)
  else
    clear(bufnr)
  end
end

local group

--- Shows the hints of a buffer the client is attached to (the client initialized), with
--- Neovim's own inlay hints where it has them, else as virtual text asked for now, after
--- each change (`config.refresh_delay` ms after the last one) and when its window scrolls.
function M.attach(client, bufnr, config)
  if buffers[bufnr] then
    return
  end
  local b = { client = client, sent = 0, applied = 0 }
  buffers[bufnr] = b
  if not compat.builtin_inlay_hints() then
    b.refresh = compat.debounced(config.refresh_delay, function()
      request(bufnr)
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
    if not group then
      group = vim.api.nvim_create_augroup('wrlc_inlay_hints', { clear = true })
      vim.api.nvim_create_autocmd('WinScrolled', {
        group = group,
        callback = function(args)
          local win = tonumber(args.match)
          local shown = win and vim.api.nvim_win_is_valid(win) and buffers[vim.api.nvim_win_get_buf(win)]
          if shown and shown.refresh and vim.api.nvim_buf_line_count(vim.api.nvim_win_get_buf(win)) > M.whole_buffer_lines then
            shown.refresh.start()
          end
        end,
      })
    end
  end
  apply(bufnr)
end

--- Forgets a buffer (its server stopped, or the buffer was unloaded) and removes its hints.
function M.detach(bufnr)
  local b = buffers[bufnr]
  if not b then
    return
  end
  buffers[bufnr] = nil
  if b.refresh then
    b.refresh.close()
    clear(bufnr)
  end
end

--- Turns the hints of every wrlc buffer on or off: `on`, `off` or `toggle`.
function M.set(state)
  if state == 'toggle' then
    M.enabled = not M.enabled
  elseif state == 'on' or state == 'off' then
    M.enabled = state == 'on'
  else
    error("expected 'on', 'off' or 'toggle', got " .. vim.inspect(state))
  end
  for bufnr in pairs(buffers) do
    apply(bufnr)
  end
end

return M
