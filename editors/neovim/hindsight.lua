-- Hindsight missions, maps and scenarios in Neovim, through `hindsight lsp` (docs/editors.md).
-- Put this file in ~/.config/nvim/plugin/ (or require it from init.lua). Neovim 0.8 or later has
-- vim.lsp.start; on 0.7 (Debian 12's) the same client is started with vim.lsp.start_client.
local command = { "hindsight", "lsp" } -- or the full path of a virtual environment's bin/hindsight

local function root(file)
  local found = vim.fs and vim.fs.find({ ".git" }, { upward = true, path = vim.fs.dirname(file) })[1]
  return found and vim.fs.dirname(found) or vim.fn.fnamemodify(file, ":p:h")
end

local client_id = nil

local function attach(event)
  if vim.lsp.start then
    vim.lsp.start({ name = "hindsight", cmd = command, root_dir = root(event.file) })
    return
  end
  if client_id == nil or vim.lsp.get_client_by_id(client_id) == nil then
    client_id = vim.lsp.start_client({ name = "hindsight", cmd = command, root_dir = vim.fn.getcwd() })
  end
  vim.lsp.buf_attach_client(event.buf, client_id)
end

vim.api.nvim_create_autocmd({ "BufReadPost", "BufNewFile" }, {
  pattern = { "*.spec", "*.map.yaml", "*.scenario.yaml" },
  callback = attach,
  desc = "hindsight lsp",
})
