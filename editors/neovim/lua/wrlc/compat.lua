-- What differs between the Neovim versions the plugin runs on (0.7.2 and later): how client
-- methods are called, how a buffer's clients are listed, and which LSP features are built in.

local M = {}

-- Calls a client method: `client.f(...)` before Neovim 0.11, `client:f(...)` since.
function M.call(client, name, ...)
  if vim.fn.has('nvim-0.11') == 1 then
    return client[name](client, ...)
  end
  return client[name](...)
end

--- The clients attached to a buffer.
function M.buffer_clients(bufnr)
  if vim.lsp.get_clients then
    return vim.lsp.get_clients({ bufnr = bufnr })
  end
  return vim.lsp.buf_get_clients(bufnr)
end

--- Neovim shows LSP inlay hints itself (0.10+: vim.lsp.inlay_hint).
function M.builtin_inlay_hints()
  return vim.fn.has('nvim-0.10') == 1 and type(vim.lsp.inlay_hint) == 'table' and type(vim.lsp.inlay_hint.enable) == 'function'
end

--- Neovim folds from LSP folding ranges itself (0.11+: vim.lsp.foldexpr).
function M.builtin_folding()
  return vim.fn.has('nvim-0.11') == 1 and type(vim.lsp.foldexpr) == 'function'
end

--- Virtual text can go inside a line (0.10+); before, only at its end.
function M.inline_virtual_text()
  return vim.fn.has('nvim-0.10') == 1
end

--- A buffer's windows in the current tab page and the others.
function M.windows_of(bufnr)
  local wins = {}
  for _, win in ipairs(vim.api.nvim_list_wins()) do
    if vim.api.nvim_win_get_buf(win) == bufnr then
      table.insert(wins, win)
    end
  end
  return wins
end

--- A timer that runs `fn` (on the main loop) once `delay` ms have passed without another
--- `start()`.
function M.debounced(delay, fn)
  local timer = vim.loop.new_timer()
  local d = {}
  function d.start()
    timer:stop()
    timer:start(delay, 0, vim.schedule_wrap(fn))
  end
  function d.close()
    timer:stop()
    if not timer:is_closing() then
      timer:close()
    end
  end
  return d
end

return M
