-- The wrlc commands exist as soon as the plugin is loaded; the server starts for VRML buffers
-- once require('wrlc').setup{} has been called (from init.lua).
if vim.g.loaded_wrlc then
  return
end
vim.g.loaded_wrlc = true
if vim.fn.has('nvim-0.7') == 0 then
  vim.notify('wrlc: needs Neovim 0.7 or later', vim.log.levels.WARN)
  return
end
require('wrlc').create_commands()
