-- wrlc for Neovim: starts `wrlc lsp` for VRML97 buffers (filetype `vrml`) and adds commands
-- for the server's coding commands, folds from the server's folding ranges and its inlay hints
-- (wrlc.folding, wrlc.inlay_hints). Works on Neovim 0.7.2 and later: it uses
-- vim.lsp.start_client and vim.lsp.buf_attach_client, not vim.lsp.start (0.8+).
--
--   require('wrlc').setup {
--     cmd = { 'wrlc', 'lsp' },            -- the server's command line
--     settings = { tolerance = 1e-4 },    -- the `wrlc.*` settings (tolerance, posBits, ...)
--   }

local compat = require('wrlc.compat')
local folding = require('wrlc.folding')
local inlay_hints = require('wrlc.inlay_hints')

local M = {}

-- The server's workspace/executeCommand names; each takes the document's URI, and `encode` and
-- `decode` an LSP range after it (the nodes it overlaps; an empty one, the node around it).
M.commands = {
  encode_all = 'wrlc.encodeAll',
  decode_all = 'wrlc.decodeAll',
  analyze_file = 'wrlc.analyzeFile',
  encode = 'wrlc.encode',
  decode = 'wrlc.decode',
}

local defaults = {
  cmd = { 'wrlc', 'lsp' },
  filetypes = { 'vrml' },
  -- The `wrlc` section that workspace/configuration answers with: tolerance, posBits, texBits,
  -- angleTolerance, rawNormals, lossless, predictor, decoders, wrapArrays, strict. Unset ones get `wrlc encode`'s
  -- defaults.
  settings = {},
  -- Files or directories whose presence marks the project root, searched upward.
  root_markers = { '.git' },
  flags = { debounce_text_changes = 100 },
  -- Folds from the server's folding ranges ('foldmethod' expr in the buffer's windows); a
  -- closed fold shows the server's summary of it.
  folding = true,
  -- The 'foldlevel' a window gets when it first shows a wrlc buffer (99: every fold open);
  -- false leaves the window's own.
  fold_level = 99,
  -- The server's inlay hints (what each coded node decodes to); :WrlcInlayHints toggles them.
  inlay_hints = true,
  -- Milliseconds after the last change before folds and hints are asked for again (Neovim
  -- 0.7 to 0.10; later ones fold and show hints themselves).
  refresh_delay = 200,
  on_attach = nil,
  on_init = nil,
  -- Merged into Neovim's client capabilities.
  capabilities = nil,
}

M.config = vim.deepcopy(defaults)

-- One client per root directory.
local clients = {}

local function notify(msg, level)
  vim.notify('wrlc: ' .. msg, level or vim.log.levels.INFO)
end

-- A table that encodes as a JSON object even when empty.
local function as_object(t)
  if t == nil or next(t) == nil then
    return vim.empty_dict()
  end
  return t
end

local call = compat.call

local function root_dir(bufnr)
  local name = vim.api.nvim_buf_get_name(bufnr)
  local dir = name ~= '' and vim.fn.fnamemodify(name, ':p:h') or vim.fn.getcwd()
  for _, marker in ipairs(M.config.root_markers or {}) do
    local found = vim.fn.finddir(marker, dir .. ';')
    if found == '' then
      found = vim.fn.findfile(marker, dir .. ';')
    end
    if found ~= '' then
      return vim.fn.fnamemodify(found, ':p:h:h')
    end
  end
  return dir
end

-- Answers workspace/configuration from the `settings` given to setup().
local function on_configuration(_, params)
  local result = {}
  for i, item in ipairs((params and params.items) or {}) do
    local section = item.section
    if section == nil or section == '' then
      result[i] = { wrlc = as_object(M.config.settings) }
    elseif section == 'wrlc' then
      result[i] = as_object(M.config.settings)
    elseif section:sub(1, 5) == 'wrlc.' then
      local v = M.config.settings[section:sub(6)]
      result[i] = v == nil and vim.NIL or v
    else
      result[i] = vim.NIL
    end
  end
  return result
end

-- The client's capabilities: Neovim's, and workspace/configuration, which the handler above
-- answers (Neovim 0.7 answers it too but does not say so, and then the server would only
-- read the settings of didChangeConfiguration).
local function capabilities()
  local caps = vim.tbl_deep_extend('force', vim.lsp.protocol.make_client_capabilities(), M.config.capabilities or {})
  caps.workspace = caps.workspace or {}
  caps.workspace.configuration = true
  return caps
end

-- The buffers whose folds and hints are shown, by client id.
local featured = {}

-- Folds and inlay hints for a buffer, once its client is initialized.
local function on_attach(client, bufnr)
  local config = M.config
  if config.folding then
    folding.attach(client, bufnr, config)
  end
  inlay_hints.attach(client, bufnr, config)
  featured[client.id] = featured[client.id] or {}
  featured[client.id][bufnr] = true
  if config.on_attach then
    config.on_attach(client, bufnr)
  end
end

-- A stopped client's buffers lose its folds and hints (on the main loop: on_exit may run
-- where the API cannot be called).
local function forget_buffers(client_id)
  local buffers = featured[client_id] or {}
  featured[client_id] = nil
  vim.schedule(function()
    for bufnr in pairs(buffers) do
      folding.detach(bufnr)
      inlay_hints.detach(bufnr)
    end
  end)
end

local function start_client(root)
  local config = M.config
  local id
  id = vim.lsp.start_client({
    name = 'wrlc',
    cmd = config.cmd,
    root_dir = root,
    flags = config.flags,
    capabilities = capabilities(),
    settings = { wrlc = as_object(config.settings) },
    handlers = { ['workspace/configuration'] = on_configuration },
    on_init = function(client, result)
      -- For servers that do not pull: the settings, pushed once.
      call(client, 'notify', 'workspace/didChangeConfiguration', { settings = { wrlc = as_object(M.config.settings) } })
      if config.on_init then
        config.on_init(client, result)
      end
    end,
    on_attach = on_attach,
    on_exit = function()
      forget_buffers(id)
      for r, cid in pairs(clients) do
        if cid == id then
          clients[r] = nil
        end
      end
    end,
  })
  return id
end

--- Starts the server for a buffer (once per root directory) and attaches the buffer to it.
--- Returns the client id, or nil when the server could not be started.
function M.attach(bufnr)
  bufnr = (bufnr == nil or bufnr == 0) and vim.api.nvim_get_current_buf() or bufnr
  local root = root_dir(bufnr)
  local id = clients[root]
  if id == nil or vim.lsp.get_client_by_id(id) == nil then
    id = start_client(root)
    if id == nil then
      notify('could not start ' .. table.concat(M.config.cmd, ' '), vim.log.levels.ERROR)
      return nil
    end
    clients[root] = id
  end
  vim.lsp.buf_attach_client(bufnr, id)
  return id
end

--- The wrlc client attached to a buffer, if any.
function M.client(bufnr)
  bufnr = (bufnr == nil or bufnr == 0) and vim.api.nvim_get_current_buf() or bufnr
  for _, client in pairs(compat.buffer_clients(bufnr)) do
    if client.name == 'wrlc' then
      return client
    end
  end
  return nil
end

local function offers(client, command)
  local caps = client.server_capabilities or client.resolved_capabilities or {}
  local provider = caps.executeCommandProvider or caps.execute_command
  local list = type(provider) == 'table' and provider.commands or {}
  return vim.tbl_contains(list, command)
end

--- Sends one of the server's commands for a buffer; `on_done(err, result)` runs when it is
--- answered (by then the server has applied its edit to the buffer). `extra` are arguments
--- after the buffer's URI (the range of wrlc.encode and wrlc.decode), or a function of the
--- client that returns them.
function M.execute(command, bufnr, on_done, extra)
  bufnr = (bufnr == nil or bufnr == 0) and vim.api.nvim_get_current_buf() or bufnr
  local client = M.client(bufnr)
  if not client then
    notify('no wrlc server is attached to this buffer', vim.log.levels.WARN)
    return false
  end
  if client.initialized and not offers(client, command) then
    notify('this server does not offer ' .. command, vim.log.levels.WARN)
    return false
  end
  local arguments = { vim.uri_from_bufnr(bufnr) }
  if type(extra) == 'function' then
    extra = extra(client)
  end
  for _, a in ipairs(extra or {}) do
    table.insert(arguments, a)
  end
  local params = { command = command, arguments = arguments }
  local function handler(err, result)
    if err then
      notify(command .. ': ' .. (err.message or vim.inspect(err)), vim.log.levels.ERROR)
    end
    if on_done then
      on_done(err, result)
    end
  end
  call(client, 'request', 'workspace/executeCommand', params, handler, bufnr)
  return true
end

function M.encode_all(bufnr, on_done)
  return M.execute(M.commands.encode_all, bufnr, on_done)
end

function M.decode_all(bufnr, on_done)
  return M.execute(M.commands.decode_all, bufnr, on_done)
end

-- The LSP column of byte `byte` (0-based) of `text`, in the client's offset encoding (UTF-16
-- unless the server chose another).
local function column(text, byte, encoding)
  if encoding == 'utf-8' or encoding == 'utf8' then
    return byte
  end
  local units = 0
  for i = 1, math.min(byte, #text) do
    local b = text:byte(i)
    if b < 0x80 or b >= 0xC0 then
      -- The first byte of a character; outside the BMP it is two UTF-16 units.
      units = units + ((b >= 0xF0 and encoding ~= 'utf-32' and encoding ~= 'utf32') and 2 or 1)
    end
  end
  return units
end

local function line_text(bufnr, row)
  return vim.api.nvim_buf_get_lines(bufnr, row, row + 1, false)[1] or ''
end

--- The LSP range of a command on a buffer: with `line1`/`line2` (1-based, inclusive) from the
--- first line's start to the end of the last; without, the cursor as an empty range.
function M.range(bufnr, line1, line2, encoding)
  bufnr = (bufnr == nil or bufnr == 0) and vim.api.nvim_get_current_buf() or bufnr
  encoding = encoding or 'utf-16'
  if line1 == nil then
    local row, byte = 0, 0
    if vim.api.nvim_get_current_buf() == bufnr then
      local cursor = vim.api.nvim_win_get_cursor(0)
      row, byte = cursor[1] - 1, cursor[2]
    end
    local position = { line = row, character = column(line_text(bufnr, row), byte, encoding) }
    return { start = position, ['end'] = vim.deepcopy(position) }
  end
  local first, last = math.min(line1, line2) - 1, math.max(line1, line2) - 1
  local text = line_text(bufnr, last)
  return { start = { line = first, character = 0 }, ['end'] = { line = last, character = column(text, #text, encoding) } }
end

-- The arguments after the URI of wrlc.encode / wrlc.decode, once the client is known.
local function range_argument(bufnr, range)
  return function(client)
    if range ~= nil then
      return { range }
    end
    return { M.range(bufnr, nil, nil, client.offset_encoding) }
  end
end

--- Codes the codable nodes overlapping `range` (an LSP range; nil: the node at the cursor).
function M.encode(bufnr, range, on_done)
  return M.execute(M.commands.encode, bufnr, on_done, range_argument(bufnr, range))
end

--- Decodes the coded nodes overlapping `range` (an LSP range; nil: the node at the cursor).
function M.decode(bufnr, range, on_done)
  return M.execute(M.commands.decode, bufnr, on_done, range_argument(bufnr, range))
end

-- A :Wrlc command with a range: the lines given, or the cursor.
local function on_range(run)
  return function(opts)
    local bufnr = vim.api.nvim_get_current_buf()
    local range = nil
    if opts.range and opts.range > 0 then
      local client = M.client(bufnr)
      range = M.range(bufnr, opts.line1, opts.line2, client and client.offset_encoding)
    end
    run(bufnr, range)
  end
end

--- Asks the server to analyse the buffer's file from disk and shows the answer.
function M.analyze_file(bufnr)
  return M.execute(M.commands.analyze_file, bufnr, function(err, result)
    if err or result == nil or result == vim.NIL then
      return
    end
    local text = type(result) == 'string' and result or vim.inspect(result)
    notify(text)
  end)
end

--- Shows (`on`), hides (`off`) or toggles (`toggle`) the inlay hints of every wrlc buffer.
function M.inlay_hints(state)
  inlay_hints.set(state or 'toggle')
end

--- Defines :WrlcEncodeAll, :WrlcDecodeAll, :WrlcEncode, :WrlcDecode, :WrlcAnalyzeFile,
--- :WrlcInlayHints and :WrlcRestart.
function M.create_commands()
  local create = vim.api.nvim_create_user_command
  create('WrlcEncodeAll', function()
    M.encode_all(0)
  end, { desc = 'wrlc: code every mesh and interpolator of the buffer' })
  create('WrlcDecodeAll', function()
    M.decode_all(0)
  end, { desc = 'wrlc: decode every coded node of the buffer' })
  create('WrlcEncode', on_range(M.encode), {
    range = true,
    desc = 'wrlc: code the meshes and interpolators in the lines given (or at the cursor)',
  })
  create('WrlcDecode', on_range(M.decode), {
    range = true,
    desc = 'wrlc: decode the coded nodes in the lines given (or at the cursor)',
  })
  create('WrlcAnalyzeFile', function()
    M.analyze_file(0)
  end, { desc = "wrlc: analyse the buffer's file from disk" })
  create('WrlcInlayHints', function(opts)
    local state = opts.args ~= '' and opts.args or 'toggle'
    if not vim.tbl_contains({ 'on', 'off', 'toggle' }, state) then
      notify(':WrlcInlayHints takes on, off or toggle, not ' .. state, vim.log.levels.ERROR)
      return
    end
    M.inlay_hints(state)
  end, {
    nargs = '?',
    complete = function()
      return { 'on', 'off', 'toggle' }
    end,
    desc = 'wrlc: show, hide or toggle the inlay hints (on, off, toggle)',
  })
  create('WrlcRestart', function()
    M.restart()
  end, { desc = 'wrlc: restart the language server' })
end

--- Stops every wrlc client and attaches the VRML buffers again.
function M.restart()
  for root, id in pairs(clients) do
    vim.lsp.stop_client(id)
    clients[root] = nil
  end
  vim.defer_fn(function()
    for _, buf in ipairs(vim.api.nvim_list_bufs()) do
      if vim.api.nvim_buf_is_loaded(buf) and vim.tbl_contains(M.config.filetypes, vim.bo[buf].filetype) then
        M.attach(buf)
      end
    end
  end, 200)
end

local group

function M.setup(opts)
  M.config = vim.tbl_deep_extend('force', vim.deepcopy(defaults), opts or {})
  if opts and opts.cmd then
    M.config.cmd = opts.cmd -- a list: replaced, not merged element by element
  end
  if opts and opts.root_markers then
    M.config.root_markers = opts.root_markers
  end
  -- `settings` may be the `wrlc` section itself or a table holding it under `wrlc`.
  if type(M.config.settings.wrlc) == 'table' then
    M.config.settings = M.config.settings.wrlc
  end
  inlay_hints.set(M.config.inlay_hints and 'on' or 'off')
  M.create_commands()
  group = vim.api.nvim_create_augroup('wrlc', { clear = true })
  vim.api.nvim_create_autocmd('FileType', {
    group = group,
    pattern = M.config.filetypes,
    callback = function(args)
      M.attach(args.buf)
    end,
  })
  -- Buffers that already have the filetype.
  for _, buf in ipairs(vim.api.nvim_list_bufs()) do
    if vim.api.nvim_buf_is_loaded(buf) and vim.tbl_contains(M.config.filetypes, vim.bo[buf].filetype) then
      M.attach(buf)
    end
  end
  -- Settings changed after start: tell the running servers, which read them again.
  for _, id in pairs(clients) do
    local client = vim.lsp.get_client_by_id(id)
    if client then
      client.config.settings = { wrlc = as_object(M.config.settings) }
      call(client, 'notify', 'workspace/didChangeConfiguration', { settings = client.config.settings })
    end
  end
end

return M
