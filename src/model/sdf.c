/* SDF reading toolkit (see sdf.h): guarded XML parsing, typed values,
 * collision geometry and model:// resolution.
 *
 * XML hardening: a world file is untrusted input. It is read with a size
 * limit checked by stat() before reading; libxml2 runs without network,
 * without loading external DTDs and without entity substitution, and any
 * <!DOCTYPE> stops the parser at once, so neither entity expansion
 * ("billion laughs") nor external entities (local file disclosure) can
 * happen. libxml2's own depth limit (256) bounds nesting. libxml2 reports
 * through a structured handler on the parser context, never to stderr. */
#include "sdf.h"
#include "microga/hash.h"

#include <ctype.h>
#include <errno.h>
#include <libxml/SAX2.h>
#include <libxml/parser.h>
#include <libxml/parserInternals.h>
#include <limits.h>
#include <math.h>
#include <stdarg.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

/* ---- parsing ---- */

typedef struct ParseState {
  int failed;
  int line;
  int out_of_memory; /* libxml2 could not allocate: the machine's failure, not the file's */
  char msg[512];
} ParseState;

static void setParseError(ParseState *st, int line, const char *msg) {
  if (st->failed) return; /* the first error is the one worth reading */
  st->failed = 1;
  st->line = line;
  snprintf(st->msg, sizeof st->msg, "%s", msg);
  size_t n = strlen(st->msg);
  while (n > 0 && isspace((unsigned char)st->msg[n - 1])) st->msg[--n] = '\0';
  /* libxml2 adds detail on further lines ("\nBytes: 0xFF ..."); errors are one line */
  for (char *c = st->msg; *c; c++)
    if (iscntrl((unsigned char)*c)) *c = ' ';
}

static void onXmlError(void *ctx, xmlErrorPtr e) {
  xmlParserCtxtPtr ctxt = ctx;
  if (!ctxt || !e || e->level == XML_ERR_WARNING) return;
  if (e->code == XML_ERR_NO_MEMORY) ((ParseState *)ctxt->_private)->out_of_memory = 1;
  const char *msg = e->message ? e->message : "XML error";
  /* libxml2's advice (XML_PARSE_HUGE) is not the user's to take */
  if (strncmp(msg, "Excessive depth", 15) == 0) msg = "elements nest too deeply (limit 256 levels)";
  setParseError(ctxt->_private, e->line, msg);
}

/* any DOCTYPE: the only way to declare entities, so refuse it before any
 * declaration inside is read */
static void onDoctype(void *ctx, const xmlChar *name, const xmlChar *ext_id,
                      const xmlChar *sys_id) {
  (void)name, (void)ext_id, (void)sys_id;
  xmlParserCtxtPtr ctxt = ctx;
  setParseError(ctxt->_private, xmlSAX2GetLineNumber(ctx),
                "<!DOCTYPE> is not allowed (SDF uses no DTD; entities are refused)");
  xmlStopParser(ctxt);
}

static void onEntityDecl(void *ctx, const xmlChar *name, int type, const xmlChar *public_id,
                         const xmlChar *system_id, xmlChar *content) {
  (void)type, (void)public_id, (void)system_id, (void)content;
  xmlParserCtxtPtr ctxt = ctx;
  char msg[200];
  snprintf(msg, sizeof msg, "entity declaration '%.64s' is not allowed", (const char *)name);
  setParseError(ctxt->_private, xmlSAX2GetLineNumber(ctx), msg);
  xmlStopParser(ctxt);
}

/* libxml2's encoding layer reports without a parser context, straight to
 * its generic handler (stderr); the parse fails anyway and says where */
static void quietXml(void *ctx, const char *msg, ...) { (void)ctx, (void)msg; }

int mgSdf_parse(const char *xml, size_t len, const char *name, mgSdfDoc *doc, mgError *err) {
  memset(doc, 0, sizeof *doc);
  if (strlen(name) >= sizeof doc->path)
    return mgError_set(err, MG_EXIT_INPUT, "%.200s...: path too long", name);
  snprintf(doc->path, sizeof doc->path, "%s", name);
  doc->hash = mgFnv1a64(MG_FNV1A64_OFFSET, xml, len);
  if (len == 0) return mgError_set(err, MG_EXIT_INPUT, "%s:1: file is empty", name);
  if (len > MG_SDF_FILE_MAX || len > INT_MAX)
    return mgError_set(err, MG_EXIT_INPUT, "%s: too large (%zu bytes, limit %u)", name, len,
                       MG_SDF_FILE_MAX);
  xmlGenericErrorFunc saved_handler = xmlGenericError;
  void *saved_handler_ctx = xmlGenericErrorContext;
  xmlSetGenericErrorFunc(NULL, quietXml);
  xmlParserCtxtPtr ctxt = xmlCreateMemoryParserCtxt(xml, (int)len);
  if (!ctxt) {
    xmlSetGenericErrorFunc(saved_handler_ctx, saved_handler);
    return mgError_set(err, MG_EXIT_RUNTIME, "%s: out of memory (an XML parser)", name);
  }
  ParseState st = {0};
  ctxt->_private = &st;
  ctxt->sax->serror = onXmlError;
  ctxt->sax->internalSubset = onDoctype;
  ctxt->sax->externalSubset = onDoctype;
  ctxt->sax->entityDecl = onEntityDecl;
  /* no XML_PARSE_NOENT, no XML_PARSE_DTDLOAD, no XML_PARSE_HUGE: on purpose */
  xmlCtxtUseOptions(ctxt, XML_PARSE_NONET | XML_PARSE_BIG_LINES);
  xmlParseDocument(ctxt);
  xmlSetGenericErrorFunc(saved_handler_ctx, saved_handler);
  xmlDocPtr parsed = ctxt->myDoc;
  int ok = ctxt->wellFormed && !st.failed && parsed && xmlDocGetRootElement(parsed);
  if (!ok && !st.failed) setParseError(&st, ctxt->input ? ctxt->input->line : 0, "not XML");
  xmlFreeParserCtxt(ctxt);
  if (!ok) {
    if (parsed) xmlFreeDoc(parsed);
    if (st.out_of_memory) return mgError_set(err, MG_EXIT_RUNTIME, "%s: out of memory (XML)", name);
    return mgError_set(err, MG_EXIT_INPUT, "%s:%d: invalid XML: %s", name,
                       st.line > 0 ? st.line : 1, st.msg);
  }
  doc->doc = parsed;
  return 0;
}

int mgSdf_read(const char *path, mgSdfDoc *doc, mgError *err) {
  char *buf;
  size_t len;
  memset(doc, 0, sizeof *doc);
  if (mgFile_read(path, MG_SDF_FILE_MAX, &buf, &len, err) != 0) return -1;
  int rc = mgSdf_parse(buf, len, path, doc, err);
  free(buf);
  return rc;
}

void mgSdf_free(mgSdfDoc *doc) {
  if (doc->doc) xmlFreeDoc(doc->doc);
  doc->doc = NULL;
}

/* ---- element access ---- */

static int isNamed(const xmlNode *n, const char *name) {
  return n->type == XML_ELEMENT_NODE && (!name || strcmp((const char *)n->name, name) == 0);
}

xmlNode *mgSdf_child(const xmlNode *parent, const char *name) {
  for (xmlNode *n = parent ? parent->children : NULL; n; n = n->next)
    if (isNamed(n, name)) return n;
  return NULL;
}

xmlNode *mgSdf_next(const xmlNode *node, const char *name) {
  for (xmlNode *n = node->next; n; n = n->next)
    if (isNamed(n, name)) return n;
  return NULL;
}

int mgSdf_line(const xmlNode *node) {
  long line = node ? xmlGetLineNo(node) : 0;
  return line > 0 && line < INT_MAX ? (int)line : 1;
}

int mgSdf_fail(const mgSdfDoc *doc, const xmlNode *node, mgError *err, const char *fmt, ...) {
  char msg[800];
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(msg, sizeof msg, fmt, ap);
  va_end(ap);
  /* quoted file text may span lines; an error stays on one */
  for (char *c = msg; *c; c++)
    if (iscntrl((unsigned char)*c)) *c = ' ';
  return mgError_set(err, MG_EXIT_INPUT, "%s:%d: %s", doc->path, mgSdf_line(node), msg);
}

/* appends the text of the nodes from first on (and of their elements'
 * children, as xmlNodeGetContent reads them) to buf[*n..size); 1 when it
 * did not all fit. libxml2's own copy would be an allocation that can fail
 * and look like no text */
static int appendText(const xmlNode *first, char *buf, size_t size, size_t *n) {
  int over = 0;
  for (const xmlNode *c = first; c; c = c->next) {
    if (c->type == XML_ELEMENT_NODE) {
      over |= appendText(c->children, buf, size, n);
    } else if ((c->type == XML_TEXT_NODE || c->type == XML_CDATA_SECTION_NODE) && c->content) {
      size_t len = strlen((const char *)c->content);
      size_t room = size - 1 - *n, take = len < room ? len : room;
      memcpy(buf + *n, c->content, take);
      *n += take;
      over |= take < len;
    }
  }
  buf[*n] = '\0';
  return over;
}

int mgSdf_content(const xmlNode *node, char *buf, size_t size) {
  size_t n = 0;
  buf[0] = '\0';
  return node && appendText(node->children, buf, size, &n) ? -1 : 0;
}

int mgSdf_prop(const xmlNode *node, const char *name, char *buf, size_t size) {
  buf[0] = '\0';
  const xmlAttr *a = xmlHasProp(node, (const xmlChar *)name);
  if (!a || a->type != XML_ATTRIBUTE_NODE) return 0;
  size_t n = 0;
  return appendText(a->children, buf, size, &n) ? -1 : 1;
}

int mgSdf_text(const mgSdfDoc *doc, const xmlNode *node, char *buf, size_t size, mgError *err) {
  char content[MG_SDF_TEXT_MAX];
  if (mgSdf_content(node, content, sizeof content) != 0)
    return mgSdf_fail(doc, node, err, "<%s> text is too long (limit %zu characters)",
                      (const char *)node->name, sizeof content - 1);
  const char *s = content;
  while (isspace((unsigned char)*s)) s++;
  size_t n = strlen(s);
  while (n > 0 && isspace((unsigned char)s[n - 1])) n--;
  int rc = 0;
  if (n >= size)
    rc = mgSdf_fail(doc, node, err, "<%s> text is too long (limit %zu characters)",
                    (const char *)node->name, size - 1);
  else {
    memcpy(buf, s, n);
    buf[n] = '\0';
  }
  return rc;
}

int mgSdf_attr(const mgSdfDoc *doc, const xmlNode *node, const char *name, char *buf,
               size_t size, mgError *err) {
  if (mgSdf_prop(node, name, buf, size) >= 0) return 0;
  buf[0] = '\0';
  return mgSdf_fail(doc, node, err, "<%s %s=...> is too long (limit %zu characters)",
                    (const char *)node->name, name, size - 1);
}

int mgSdf_numbers(const mgSdfDoc *doc, const xmlNode *node, int n, double *out, mgError *err) {
  char content[MG_SDF_TEXT_MAX];
  const char *elem = (const char *)node->name;
  if (mgSdf_content(node, content, sizeof content) != 0)
    return mgSdf_fail(doc, node, err, "<%s> text is too long (limit %zu characters)", elem,
                      sizeof content - 1);
  const char *s = content;
  int count = 0, rc = 0;
  while (rc == 0) {
    while (isspace((unsigned char)*s)) s++;
    if (!*s) break;
    const char *end = s;
    while (*end && !isspace((unsigned char)*end)) end++;
    char tok[64];
    size_t len = (size_t)(end - s);
    if (count >= n) {
      rc = mgSdf_fail(doc, node, err, "<%s> has more than %d value%s", elem, n, n == 1 ? "" : "s");
      break;
    }
    if (len >= sizeof tok) {
      rc = mgSdf_fail(doc, node, err, "<%s>: '%.20s...' is not a number", elem, s);
      break;
    }
    memcpy(tok, s, len);
    tok[len] = '\0';
    char *stop;
    errno = 0;
    double v = strtod(tok, &stop);
    if (stop != tok + len || stop == tok)
      rc = mgSdf_fail(doc, node, err, "<%s>: '%s' is not a number", elem, tok);
    else if (!isfinite(v) || (errno == ERANGE && fabs(v) > 1.0))
      rc = mgSdf_fail(doc, node, err, "<%s>: '%s' is not a finite number", elem, tok);
    else if (fabs(v) > MG_SDF_VALUE_LIMIT)
      rc = mgSdf_fail(doc, node, err, "<%s>: %s is out of range (limit %g)", elem, tok,
                      MG_SDF_VALUE_LIMIT);
    else
      out[count++] = v;
    s = end;
  }
  if (rc == 0 && count != n)
    rc = mgSdf_fail(doc, node, err, "<%s> needs %d value%s, found %d", elem, n, n == 1 ? "" : "s",
                    count);
  return rc;
}

int mgSdf_childNumber(const mgSdfDoc *doc, const xmlNode *parent, const char *name,
                      double fallback, double *out, mgError *err) {
  xmlNode *n = mgSdf_child(parent, name);
  if (!n) {
    *out = fallback;
    return 0;
  }
  return mgSdf_numbers(doc, n, 1, out, err);
}

int mgSdf_childPositive(const mgSdfDoc *doc, const xmlNode *parent, const char *name,
                        double fallback, double *out, mgError *err) {
  if (mgSdf_childNumber(doc, parent, name, fallback, out, err) != 0) return -1;
  if (!(*out > 0.0))
    return mgSdf_fail(doc, mgSdf_child(parent, name) ? mgSdf_child(parent, name) : parent, err,
                      "<%s> must be positive, not %g", name, *out);
  return 0;
}

int mgSdf_surfaceMu(const mgSdfDoc *doc, const xmlNode *collision, double *mu, mgError *err) {
  xmlNode *ode = mgSdf_child(mgSdf_child(mgSdf_child(collision, "surface"), "friction"), "ode");
  if (mgSdf_childNumber(doc, ode, "mu", MG_DEFAULT_MU, mu, err) != 0) return -1;
  if (!(*mu >= 0))
    return mgSdf_fail(doc, mgSdf_child(ode, "mu"), err, "<mu> must not be negative, not %g", *mu);
  return 0;
}

int mgSdf_bool(const mgSdfDoc *doc, const xmlNode *node, int *out, mgError *err) {
  char s[16];
  if (mgSdf_text(doc, node, s, sizeof s, err) != 0) return -1;
  if (strcmp(s, "true") == 0 || strcmp(s, "1") == 0)
    *out = 1;
  else if (strcmp(s, "false") == 0 || strcmp(s, "0") == 0)
    *out = 0;
  else
    return mgSdf_fail(doc, node, err, "<%s> must be true or false, not '%s'",
                      (const char *)node->name, s);
  return 0;
}

int mgSdf_pose(const mgSdfDoc *doc, const xmlNode *parent, mgPose *pose, double xyzrpy[6],
               int *present, mgError *err) {
  double v[6] = {0, 0, 0, 0, 0, 0};
  xmlNode *n = mgSdf_child(parent, "pose");
  if (present) *present = n != NULL;
  if (n) {
    char frame[MG_NAME_MAX];
    if (mgSdf_attr(doc, n, "frame", frame, sizeof frame, err) != 0) return -1;
    /* SDF 1.6 frame semantics are not implemented: a pose relative to some
     * other frame would silently land in the wrong place */
    if (frame[0])
      return mgSdf_fail(doc, n, err, "<pose frame='%s'> is not supported (poses are relative "
                        "to the parent element)", frame);
    if (mgSdf_numbers(doc, n, 6, v, err) != 0) return -1;
  }
  *pose = mgPose_fromXyzRpy(v);
  if (xyzrpy) memcpy(xyzrpy, v, sizeof v);
  return 0;
}

/* ---- geometry ---- */

static int requirePositive(const mgSdfDoc *doc, const xmlNode *shape, const char *name,
                           double *out, mgError *err) {
  xmlNode *n = mgSdf_child(shape, name);
  if (!n)
    return mgSdf_fail(doc, shape, err, "<%s> needs <%s>", (const char *)shape->name, name);
  if (mgSdf_numbers(doc, n, 1, out, err) != 0) return -1;
  if (!(*out > 0.0))
    return mgSdf_fail(doc, n, err, "<%s><%s> must be positive, not %g", (const char *)shape->name,
                      name, *out);
  return 0;
}

int mgSdf_geometry(const mgSdfDoc *doc, const xmlNode *owner, mgGeom *geom, mgError *err) {
  xmlNode *g = mgSdf_child(owner, "geometry");
  if (!g) return mgSdf_fail(doc, owner, err, "<%s> has no <geometry>", (const char *)owner->name);
  xmlNode *shape = mgSdf_child(g, NULL);
  if (!shape) return mgSdf_fail(doc, g, err, "<geometry> is empty");
  const char *kind = (const char *)shape->name;
  if (strcmp(kind, "box") == 0) {
    geom->type = MG_SHAPE_BOX;
    xmlNode *size = mgSdf_child(shape, "size");
    if (!size) return mgSdf_fail(doc, shape, err, "<box> needs <size>");
    if (mgSdf_numbers(doc, size, 3, geom->size, err) != 0) return -1;
    for (int i = 0; i < 3; i++)
      if (!(geom->size[i] > 0.0))
        return mgSdf_fail(doc, size, err, "<box><size> must be positive, not %g %g %g",
                          geom->size[0], geom->size[1], geom->size[2]);
  } else if (strcmp(kind, "cylinder") == 0) {
    geom->type = MG_SHAPE_CYLINDER;
    if (requirePositive(doc, shape, "radius", &geom->radius, err) != 0 ||
        requirePositive(doc, shape, "length", &geom->length, err) != 0)
      return -1;
  } else if (strcmp(kind, "sphere") == 0) {
    geom->type = MG_SHAPE_SPHERE;
    if (requirePositive(doc, shape, "radius", &geom->radius, err) != 0) return -1;
  } else if (strcmp(kind, "plane") == 0) {
    geom->type = MG_SHAPE_PLANE;
    double nv[3] = {0, 0, 1}; /* SDF's default normal */
    xmlNode *normal = mgSdf_child(shape, "normal");
    if (normal && mgSdf_numbers(doc, normal, 3, nv, err) != 0) return -1;
    double len = sqrt(nv[0] * nv[0] + nv[1] * nv[1] + nv[2] * nv[2]);
    if (!(len > 1e-9)) return mgSdf_fail(doc, normal, err, "<plane><normal> is zero");
    for (int i = 0; i < 3; i++) geom->normal[i] = nv[i] / len;
  } else {
    return mgSdf_fail(doc, shape, err,
                      "unsupported geometry <%s> (box, cylinder, sphere and plane are)", kind);
  }
  return 0;
}

/* ---- model resolution ---- */

static int isDir(const char *path) {
  struct stat st;
  return stat(path, &st) == 0 && S_ISDIR(st.st_mode);
}

/* whether a relative path has a ".." component (and so can leave its directory) */
static int hasDotDot(const char *path) {
  for (const char *c = path; *c;) {
    size_t n = strcspn(c, "/");
    if (n == 2 && c[0] == '.' && c[1] == '.') return 1;
    c += n;
    while (*c == '/') c++;
  }
  return 0;
}

/* the SDF file of a model directory, from its model.config */
static int modelDirSdf(const char *dir, char *path, size_t size, mgSdfDoc *read,
                       mgError *err) {
  char config[4096], file[1024] = "model.sdf";
  if ((size_t)snprintf(config, sizeof config, "%s/model.config", dir) >= sizeof config)
    return mgError_set(err, MG_EXIT_INPUT, "%s: path too long", dir);
  if (access(config, F_OK) == 0) {
    mgSdfDoc cfg;
    if (mgSdf_read(config, &cfg, err) != 0) return -1;
    xmlNode *root = xmlDocGetRootElement(cfg.doc), *pick = NULL;
    /* as Gazebo does: the newest version microga reads (1.6), else the first */
    double best = 0;
    for (xmlNode *s = mgSdf_child(root, "sdf"); s; s = mgSdf_next(s, "sdf")) {
      char v[16];
      double version = mgSdf_prop(s, "version", v, sizeof v) == 1 ? strtod(v, NULL) : 0;
      if (!pick) pick = s;
      if (version <= MG_SDF_VERSION_MAX && version > best) best = version, pick = s;
    }
    int rc = pick ? mgSdf_text(&cfg, pick, file, sizeof file, err) : 0;
    if (rc == 0 && pick && (!file[0] || file[0] == '/' || hasDotDot(file)))
      rc = mgSdf_fail(&cfg, pick, err, "<sdf> must name a file inside the model directory");
    mgSdf_free(&cfg);
    if (rc != 0) return -1;
    *read = cfg;
  }
  if ((size_t)snprintf(path, size, "%s/%s", dir, file) >= size)
    return mgError_set(err, MG_EXIT_INPUT, "%s: path too long", dir);
  return 0;
}

int mgSdf_bundledDir(char *buf, size_t size) {
  /* an installed binary's own data first: <prefix>/bin/microga beside
   * <prefix>/share/microga/worlds, wherever the prefix was moved, so that
   * neither a source tree nor the configured prefix can shadow it */
  char exe[4096];
  ssize_t n = readlink("/proc/self/exe", exe, sizeof exe - 1);
  char *slash = n > 0 ? (exe[n] = '\0', strrchr(exe, '/')) : NULL;
  if (slash) {
    *slash = '\0';
    if ((size_t)snprintf(buf, size, "%s/../share/microga/worlds", exe) < size && isDir(buf))
      return 0;
  }
  /* a build tree's binary: the source tree's worlds/, then the configured
   * install directory */
  const char *fixed[] = {
#ifdef MICROGA_SOURCE_WORLDS
      MICROGA_SOURCE_WORLDS,
#endif
#ifdef MICROGA_INSTALL_WORLDS
      MICROGA_INSTALL_WORLDS,
#endif
      NULL};
  for (int i = 0; fixed[i]; i++)
    if (isDir(fixed[i]) && strlen(fixed[i]) < size) {
      snprintf(buf, size, "%s", fixed[i]);
      return 0;
    }
  return -1;
}

/* appends dir to the "looked in" list of a not-found message */
static void noteLooked(char *looked, size_t size, const char *dir) {
  size_t n = strlen(looked), d = strlen(dir);
  if (n + d + 3 > size) return; /* the message has enough places already */
  if (n) memcpy(looked + n, ", ", 2), n += 2;
  memcpy(looked + n, dir, d + 1);
}

int mgSdf_findModel(const mgSdfDoc *doc, const xmlNode *node, const char *uri, char *path,
                    size_t path_size, mgSdfDoc *config, mgError *err) {
  char candidate[4096], looked[600] = "";
  memset(config, 0, sizeof *config);
  if (strncmp(uri, "file://", 7) == 0) {
    const char *p = uri + 7;
    if (p[0] == '/')
      snprintf(candidate, sizeof candidate, "%s", p);
    else {
      const char *slash = strrchr(doc->path, '/');
      int dirlen = slash ? (int)(slash - doc->path) : 1;
      snprintf(candidate, sizeof candidate, "%.*s/%s", dirlen, slash ? doc->path : ".", p);
    }
    if (isDir(candidate)) return modelDirSdf(candidate, path, path_size, config, err);
    if (access(candidate, R_OK) == 0 && strlen(candidate) < path_size) {
      snprintf(path, path_size, "%s", candidate);
      return 0;
    }
    return mgSdf_fail(doc, node, err, "cannot find %s (%s)", uri, candidate);
  }
  if (strncmp(uri, "model://", 8) != 0)
    return mgSdf_fail(doc, node, err, "unsupported URI '%s' (model:// or file:// expected)", uri);
  char name[MG_NAME_MAX];
  size_t len = strcspn(uri + 8, "/");
  if (len == 0 || len >= sizeof name)
    return mgSdf_fail(doc, node, err, "bad model URI '%s'", uri);
  memcpy(name, uri + 8, len);
  name[len] = '\0';
  if (strcmp(name, "..") == 0 || strcmp(name, ".") == 0)
    return mgSdf_fail(doc, node, err, "bad model URI '%s'", uri);
  const char *vars[] = {"MICROGA_MODEL_PATH", "GAZEBO_MODEL_PATH"};
  for (int v = 0; v < 2; v++) {
    const char *list = getenv(vars[v]);
    while (list && *list) {
      size_t dlen = strcspn(list, ":");
      if (dlen > 0 && dlen < 3000) {
        snprintf(candidate, sizeof candidate, "%.*s/%s", (int)dlen, list, name);
        if (isDir(candidate)) return modelDirSdf(candidate, path, path_size, config, err);
        char dir[3001];
        snprintf(dir, sizeof dir, "%.*s", (int)dlen, list);
        noteLooked(looked, sizeof looked, dir);
      }
      list += dlen;
      if (*list == ':') list++;
    }
  }
  char bundled[3000];
  if (mgSdf_bundledDir(bundled, sizeof bundled) == 0) {
    snprintf(candidate, sizeof candidate, "%s/models/%s", bundled, name);
    if (isDir(candidate)) return modelDirSdf(candidate, path, path_size, config, err);
    snprintf(candidate, sizeof candidate, "%s/models", bundled);
    noteLooked(looked, sizeof looked, candidate);
  }
  return mgSdf_fail(doc, node, err, "cannot find %s (looked in %s)", uri,
                    looked[0] ? looked : "no model directory");
}

/* ---- lights and actors ---- */

int mgSdf_isLightOnly(const xmlNode *root) {
  return strcmp((const char *)root->name, "sdf") == 0 && mgSdf_child(root, "light") &&
         !mgSdf_child(root, "model");
}

int mgSdf_refuseActor(const mgSdfDoc *doc, const xmlNode *actor, mgError *err) {
  char name[MG_NAME_MAX];
  if (mgSdf_attr(doc, actor, "name", name, sizeof name, err) != 0) return -1;
  /* Gazebo plays an actor's script without physics: its walls stop nothing
   * and its robot never touches them, so no reading of it would be right */
  return mgSdf_fail(doc, actor, err,
                    "<actor name='%s'> is animated scenery without physics, which microga "
                    "cannot simulate; convert the world with scripts/import-gazebo (walls become "
                    "static models, the robot actor's waypoints a plan)", name);
}
