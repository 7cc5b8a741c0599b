# Solve a CBF file with ECOS (Debian r-cran-ecosolver) and print one JSON line:
#   Rscript bench/ecos_cbf.R FILE.cbf [--maxit N] [--tol X] [--verbose]
# Supports the subset ipm::write_cbf produces: VAR with F cones only; CON with L+, L-, L=
# and Q cones; OBJACOORD, OBJBCOORD, ACOORD, BCOORD; OBJSENSE MIN or MAX.
# CBF rows are  a x + b in K;  ECOS form  G x + s = h, s in K, A x = b:
#   L+ and Q rows: G = -a, h = b;  L- rows: G = a, h = -b;  L= rows: A = a, b = -b.
suppressPackageStartupMessages({
  library(Matrix)
  library(ECOSolveR)
})

args <- commandArgs(trailingOnly = TRUE)
if (length(args) < 1) stop("usage: Rscript ecos_cbf.R FILE.cbf [--maxit N] [--tol X] [--verbose]")
path <- args[1]
opt <- function(name, default) {
  k <- which(args == name)
  if (length(k) == 0) default else as.numeric(args[k[1] + 1])
}
maxit <- opt("--maxit", 100)
tol <- opt("--tol", 1e-8)
verbose <- any(args == "--verbose")

t_read <- system.time({
  lines <- readLines(path)
  lines <- trimws(lines)
  lines <- lines[nchar(lines) > 0 & !startsWith(lines, "#")]
})[["elapsed"]]

kw_index <- function(kw) {
  k <- which(lines == kw)
  if (length(k) > 1) stop(sprintf("%s: duplicate keyword %s", path, kw))
  if (length(k) == 0) NA_integer_ else k
}
read_cones <- function(kw) {
  k <- kw_index(kw)
  if (is.na(k)) return(list(total = 0, names = character(0), dims = integer(0)))
  hdr <- as.integer(strsplit(lines[k + 1], "[[:space:]]+")[[1]])
  ncones <- hdr[2]
  spec <- if (ncones > 0) strsplit(lines[(k + 2):(k + 1 + ncones)], "[[:space:]]+") else list()
  names <- vapply(spec, `[`, "", 1)
  dims <- as.integer(vapply(spec, `[`, "", 2))
  if (sum(dims) != hdr[1]) stop(sprintf("%s: %s dims sum to %d, header says %d", path, kw, sum(dims), hdr[1]))
  list(total = hdr[1], names = names, dims = dims)
}
read_block <- function(kw, what) {
  k <- kw_index(kw)
  if (is.na(k)) return(NULL)
  count <- as.integer(lines[k + 1])
  if (count == 0) return(NULL)
  scan(text = lines[(k + 2):(k + 1 + count)], what = what, quiet = TRUE)
}

t_parse <- system.time({
  sense <- lines[kw_index("OBJSENSE") + 1]
  vars <- read_cones("VAR")
  cons <- read_cones("CON")
  if (any(vars$names != "F")) stop(sprintf("%s: only free (F) variable cones are supported", path))
  bad <- setdiff(unique(cons$names), c("L+", "L-", "L=", "Q"))
  if (length(bad) > 0) stop(sprintf("%s: unsupported constraint cone(s): %s", path, paste(bad, collapse = " ")))
  n <- vars$total
  m <- cons$total
  cvec <- numeric(n)
  oa <- read_block("OBJACOORD", list(0L, 0))
  if (!is.null(oa)) cvec[oa[[1]] + 1] <- cvec[oa[[1]] + 1] + oa[[2]]
  kb <- kw_index("OBJBCOORD")
  offset <- if (is.na(kb)) 0 else as.numeric(lines[kb + 1])
  if (sense == "MAX") { cvec <- -cvec; offset <- -offset }
  ac <- read_block("ACOORD", list(0L, 0L, 0))
  bvec <- numeric(m)
  bc <- read_block("BCOORD", list(0L, 0))
  if (!is.null(bc)) bvec[bc[[1]] + 1] <- bvec[bc[[1]] + 1] + bc[[2]]
  Acbf <- if (is.null(ac)) sparseMatrix(i = integer(0), j = integer(0), x = numeric(0), dims = c(m, n))
          else sparseMatrix(i = ac[[1]] + 1, j = ac[[2]] + 1, x = ac[[3]], dims = c(m, n))
  # Row kinds, in file order.
  kind <- rep(cons$names, cons$dims)
  cone_id <- rep(seq_along(cons$dims), cons$dims)
  rows_lp <- which(kind == "L+")
  rows_lm <- which(kind == "L-")
  rows_eq <- which(kind == "L=")
  rows_q <- which(kind == "Q")
  rows_l <- c(rows_lp, rows_lm)
  sign_l <- c(rep(-1, length(rows_lp)), rep(1, length(rows_lm)))
  G <- rbind(Diagonal(x = sign_l) %*% Acbf[rows_l, , drop = FALSE], -Acbf[rows_q, , drop = FALSE])
  h <- c(-sign_l * bvec[rows_l], bvec[rows_q])
  qdims <- as.integer(cons$dims[cons$names == "Q"])
  G <- as(G, "CsparseMatrix")
  Aeq <- if (length(rows_eq) > 0) as(Acbf[rows_eq, , drop = FALSE], "CsparseMatrix") else NULL
  beq <- if (length(rows_eq) > 0) -bvec[rows_eq] else numeric(0)
})[["elapsed"]]

ctrl <- ecos.control(maxit = as.integer(maxit), feastol = tol, reltol = tol, abstol = tol,
                     verbose = as.integer(verbose))
wall <- system.time({
  res <- ECOS_csolve(c = cvec, G = G, h = h,
                     dims = list(l = length(rows_l), q = if (length(qdims) > 0) qdims else NULL, e = 0L),
                     A = Aeq, b = beq, control = ctrl)
})[["elapsed"]]

num <- function(x) if (is.finite(x)) sprintf("%.12g", x) else "null"
cat(sprintf(paste0('{"solver": "ECOS (ECOSolveR %s)", "file": "%s", "n": %d, "m": %d, ',
                   '"status": "%s", "exit_flag": %d, "iterations": %d, "pcost": %s, "dcost": %s, ',
                   '"objective": %s, "pres": %s, "dres": %s, "ecos_runtime_s": %s, ',
                   '"ecos_setup_s": %s, "ecos_solve_s": %s, "wall_solve_s": %s, ',
                   '"read_s": %s, "parse_s": %s}\n'),
            as.character(packageVersion("ECOSolveR")), path, n, m, res$infostring,
            res$retcodes[["exitFlag"]], res$retcodes[["iter"]], num(res$summary[["pcost"]]),
            num(res$summary[["dcost"]]), num(res$summary[["pcost"]] + offset),
            num(res$summary[["pres"]]), num(res$summary[["dres"]]), num(res$timing[["runtime"]]),
            num(res$timing[["tsetup"]]), num(res$timing[["tsolve"]]), num(wall), num(t_read),
            num(t_parse)))
