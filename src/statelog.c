/* placeholder until the state log lands */
#include "microga/statelog.h"

int mgStatelog_begin(mgStatelogWriter *w, FILE *fp, const mgLogHeader *h, mgError *err) {
  (void)w; (void)fp; (void)h;
  return mgError_set(err, MG_EXIT_RUNTIME, "state log is not implemented yet");
}
int mgStatelog_record(mgStatelogWriter *w, const mgLogRecord *r, mgError *err) {
  (void)w; (void)r;
  return mgError_set(err, MG_EXIT_RUNTIME, "state log is not implemented yet");
}
int mgStatelog_contact(mgStatelogWriter *w, double t_s, const double pos[3], mgError *err) {
  (void)w; (void)t_s; (void)pos;
  return mgError_set(err, MG_EXIT_RUNTIME, "state log is not implemented yet");
}
int mgStatelog_end(mgStatelogWriter *w, const mgSimResult *res, mgError *err) {
  (void)w; (void)res;
  return mgError_set(err, MG_EXIT_RUNTIME, "state log is not implemented yet");
}
int mgStatelog_read(const char *path, mgLog *log, mgError *err) {
  (void)path; (void)log;
  return mgError_set(err, MG_EXIT_RUNTIME, "state log is not implemented yet");
}
int mgStatelog_readResult(const char *path, mgSimResult *res, mgError *err) {
  (void)path; (void)res;
  return mgError_set(err, MG_EXIT_RUNTIME, "state log is not implemented yet");
}
void mgLog_free(mgLog *log) { (void)log; }
