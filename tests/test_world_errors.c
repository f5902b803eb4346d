/* World loader tests for bad input: every malformed world is rejected with
 * status 3 (MG_EXIT_INPUT) and one message "test.world:LINE: ..." naming
 * the line of the offending element, and never with a half-built world.
 * Run under ASan, this also shows no error path leaks. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "ensure.h"
#include "microga/world.h"

#define HEAD "<sdf version=\"1.6\">\n<world name=\"t\">\n" /* lines 1-2; a body starts on 3 */
#define ROBOT "<include><uri>model://testbot</uri></include>\n"
#define GOAL                                                                             \
  "<model name=\"goal\"><static>true</static><pose>2 0 0 0 0 0</pose><link name=\"l\">" \
  "<visual name=\"v\"><geometry><cylinder><radius>0.2</radius><length>0.001</length>"   \
  "</cylinder></geometry></visual></link></model>\n"
#define TAIL "</world></sdf>\n"
/* a static model whose collision (all on line 3) carries the geometry / pose */
#define STATIC(pose, geometry)                                                           \
  "<model name=\"m\"><static>true</static><link name=\"l\"><collision name=\"c\"><pose>" \
  pose "</pose><geometry>" geometry "</geometry></collision></link></model>\n"
#define BOX "<box><size>1 1 1</size></box>"
/* an inline robot on line 3 with the given joints + plugin (links a, b, c) */
#define INLINE_ROBOT(links, rest)                                                         \
  "<model name=\"r\"><link name=\"a\"><collision name=\"c\"><geometry>" BOX              \
  "</geometry></collision></link><link name=\"b\"/><link name=\"c\"/>" links rest "</model>\n"
#define JOINTS                                                                            \
  "<joint name=\"j1\" type=\"revolute\"><parent>a</parent><child>b</child></joint>"       \
  "<joint name=\"j2\" type=\"revolute\"><parent>a</parent><child>c</child></joint>"
#define PLUGIN(inner) "<plugin name=\"d\" filename=\"libDiffDrivePlugin.so\">" inner "</plugin>"
#define DRIVE PLUGIN("<leftJoint>j1</leftJoint><rightJoint>j2</rightJoint>")

typedef struct Case {
  const char *xml;
  int line;          /* expected line in "test.world:LINE:" */
  const char *words; /* expected somewhere in the message */
} Case;

static const Case cases[] = {
    /* not a world at all */
    {"hello\n", 1, "invalid XML"},
    {"\n\n   \n", 4, "invalid XML"},
    {"<sdf version=\"1.6\">\n<world name=\"t\">\n<model name=\"a\">\n", 4, "invalid XML"},
    {"<sdf version=\"1.6\">\n<world name=\"t\"></sdf>\n", 2, "invalid XML"},
    {HEAD "<x a=\"1\" a=\"2\"/>" TAIL, 3, "invalid XML"},
    {HEAD "<name>&undefined;</name>" TAIL, 3, "undefined"},
    {"<world name=\"w\"/>\n", 1, "not <sdf>"},
    {"<sdf version=\"1.6\">\n<model name=\"m\"/>\n</sdf>\n", 1, "no <world>"},
    {"<sdf version=\"2.0\">\n<world name=\"w\"/></sdf>\n", 1, "version"},
    {"<sdf version=\"1.6\"><world name=\"a\"/>\n<world name=\"b\"/></sdf>\n", 2, "more than one"},
    {HEAD TAIL, 2, "no robot"},
    {HEAD GOAL TAIL, 2, "no robot"},
    {HEAD ROBOT TAIL, 2, "no goal"},
    /* entities: refused before any is declared or expanded */
    {"<?xml version=\"1.0\"?>\n<!DOCTYPE lolz [\n<!ENTITY lol \"lol\">\n"
     "<!ENTITY lol2 \"&lol;&lol;&lol;&lol;&lol;&lol;&lol;&lol;&lol;&lol;\">\n]>\n"
     "<sdf version=\"1.6\"><world name=\"&lol2;\"/></sdf>\n",
     2, "DOCTYPE"},
    {"<!DOCTYPE sdf SYSTEM \"file:///etc/hostname\">\n<sdf version=\"1.6\"/>\n", 1, "DOCTYPE"},
    /* numbers and poses */
    {HEAD STATIC("1 2 3 4 5", BOX) ROBOT GOAL TAIL, 3, "<pose> needs 6 values, found 5"},
    {HEAD STATIC("1 2 3 4 5 6 7", BOX) ROBOT GOAL TAIL, 3, "more than 6"},
    {HEAD STATIC("1 2 abc 0 0 0", BOX) ROBOT GOAL TAIL, 3, "'abc' is not a number"},
    {HEAD STATIC("1 2 3x 0 0 0", BOX) ROBOT GOAL TAIL, 3, "'3x' is not a number"},
    {HEAD STATIC("1 2 nan 0 0 0", BOX) ROBOT GOAL TAIL, 3, "not a finite number"},
    {HEAD STATIC("1 2 inf 0 0 0", BOX) ROBOT GOAL TAIL, 3, "not a finite number"},
    {HEAD STATIC("1e400 0 0 0 0 0", BOX) ROBOT GOAL TAIL, 3, "not a finite number"},
    {HEAD STATIC("1e7 0 0 0 0 0", BOX) ROBOT GOAL TAIL, 3, "out of range"},
    {HEAD "<model name=\"m\"><static>true</static>\n<pose frame=\"other\">0 0 0 0 0 0</pose>"
          "</model>\n" ROBOT GOAL TAIL, 4, "frame"},
    /* geometry */
    {HEAD STATIC("0 0 0 0 0 0", "<box><size>0 1 1</size></box>") ROBOT GOAL TAIL, 3, "positive"},
    {HEAD STATIC("0 0 0 0 0 0", "<box><size>1 1</size></box>") ROBOT GOAL TAIL, 3, "needs 3 values"},
    {HEAD STATIC("0 0 0 0 0 0", "<box/>") ROBOT GOAL TAIL, 3, "<box> needs <size>"},
    {HEAD STATIC("0 0 0 0 0 0", "<cylinder><radius>-1</radius><length>1</length></cylinder>")
         ROBOT GOAL TAIL, 3, "<radius> must be positive"},
    {HEAD STATIC("0 0 0 0 0 0", "<cylinder><radius>1</radius></cylinder>") ROBOT GOAL TAIL, 3,
     "needs <length>"},
    {HEAD STATIC("0 0 0 0 0 0", "<sphere><radius>0</radius></sphere>") ROBOT GOAL TAIL, 3,
     "positive"},
    {HEAD STATIC("0 0 0 0 0 0", "<plane><normal>0 0 0</normal></plane>") ROBOT GOAL TAIL, 3,
     "zero"},
    {HEAD STATIC("0 0 0 0 0 0", "<mesh><uri>x.dae</uri></mesh>") ROBOT GOAL TAIL, 3,
     "unsupported geometry <mesh>"},
    {HEAD STATIC("0 0 0 0 0 0", "<heightmap><uri>h.png</uri></heightmap>") ROBOT GOAL TAIL, 3,
     "unsupported geometry <heightmap>"},
    {HEAD STATIC("0 0 0 0 0 0", "") ROBOT GOAL TAIL, 3, "<geometry> is empty"},
    {HEAD "<model name=\"m\"><static>true</static><link name=\"l\"><collision name=\"c\">"
          "</collision></link></model>\n" ROBOT GOAL TAIL, 3, "has no <geometry>"},
    /* models */
    {HEAD "<model><static>true</static></model>\n" ROBOT GOAL TAIL, 3, "needs a name"},
    {HEAD "<model name=\"m\"><static>maybe</static></model>\n" ROBOT GOAL TAIL, 3,
     "true or false"},
    {HEAD "<model name=\"box\"><link name=\"l\"/></model>\n" ROBOT GOAL TAIL, 3,
     "neither static nor a robot"},
    {HEAD "<include><name>x</name></include>\n" ROBOT GOAL TAIL, 3, "needs a <uri>"},
    {HEAD "<include><uri>model://no_such_model_here</uri></include>\n" ROBOT GOAL TAIL, 3,
     "cannot find model://no_such_model_here"},
    {HEAD "<include><uri>http://example.com/m</uri></include>\n" ROBOT GOAL TAIL, 3,
     "unsupported URI"},
    {HEAD "<include><uri>model://loop</uri></include>\n" ROBOT GOAL TAIL, 0, "nest deeper"},
    {HEAD ROBOT "<include><uri>model://testbot</uri><name>twin</name></include>\n" GOAL TAIL, 4,
     "a second robot"},
    /* the goal */
    {HEAD ROBOT "<model name=\"goal\"><static>true</static><link name=\"l\">\n<visual name=\"v\">"
                "<geometry><box><size>1 1 1</size></box></geometry></visual></link></model>\n"
                TAIL, 4, "needs a <visual> with <cylinder>"},
    {HEAD ROBOT "<model name=\"goal\"><static>true</static><link name=\"l\">\n<collision name=\"c\">"
                "<geometry>" BOX "</geometry></collision></link></model>\n" TAIL, 5,
     "no <collision>"},
    {HEAD ROBOT "<model name=\"goal\"><link name=\"l\"/></model>\n" TAIL, 4, "must be <static>"},
    {HEAD ROBOT GOAL GOAL TAIL, 5, "a second goal"},
    {HEAD ROBOT "<model name=\"goal\"><static>true</static><link name=\"l\"><visual name=\"v\">"
                "<geometry><cylinder><radius>0</radius><length>1</length></cylinder></geometry>"
                "</visual></link></model>\n" TAIL, 4, "positive"},
    /* physics */
    {HEAD "<physics type=\"bullet\"/>\n" ROBOT GOAL TAIL, 3, "not supported"},
    {HEAD "<physics type=\"ode\"><max_step_size>0</max_step_size></physics>\n" ROBOT GOAL TAIL, 3,
     "must be positive"},
    {HEAD "<physics type=\"ode\"><max_step_size>0.5</max_step_size></physics>\n" ROBOT GOAL TAIL,
     3, "too coarse"},
    {HEAD "<physics type=\"ode\"><ode><solver><type>dantzig</type></solver></ode></physics>\n"
          ROBOT GOAL TAIL, 3, "world or quick"},
    {HEAD "<physics type=\"ode\"><ode><solver><iters>2.5</iters></solver></ode></physics>\n"
          ROBOT GOAL TAIL, 3, "whole number"},
    {HEAD "<gravity>0 -9.8</gravity>\n" ROBOT GOAL TAIL, 3, "needs 3 values"},
    /* the robot model */
    {HEAD INLINE_ROBOT(JOINTS, PLUGIN("<leftJoint>j1</leftJoint>")) GOAL TAIL, 3,
     "<leftJoint> and <rightJoint>"},
    {HEAD INLINE_ROBOT(JOINTS, PLUGIN("<leftJoint>j1</leftJoint><rightJoint>j9</rightJoint>"))
         GOAL TAIL, 3, "no joint named 'j9'"},
    {HEAD INLINE_ROBOT(JOINTS, PLUGIN("<leftJoint>j1</leftJoint><rightJoint>j1</rightJoint>"))
         GOAL TAIL, 3, "same joint"},
    {HEAD INLINE_ROBOT("<joint name=\"j1\" type=\"revolute\"><parent>a</parent><child>z</child>"
                       "</joint>", DRIVE) GOAL TAIL, 3, "no link named 'z'"},
    {HEAD INLINE_ROBOT("<joint name=\"j1\" type=\"prismatic\"><parent>a</parent><child>b</child>"
                       "</joint>", DRIVE) GOAL TAIL, 3, "'prismatic' is not supported"},
    {HEAD INLINE_ROBOT("<joint name=\"j1\" type=\"revolute\"><child>b</child></joint>", DRIVE)
         GOAL TAIL, 3, "needs <parent>"},
    {HEAD INLINE_ROBOT(JOINTS "<joint name=\"j1\" type=\"revolute\"><parent>a</parent>"
                       "<child>c</child></joint>", DRIVE) GOAL TAIL, 3, "two joints named 'j1'"},
    {HEAD INLINE_ROBOT(JOINTS, DRIVE DRIVE) GOAL TAIL, 3, "two drive plugins"},
    {HEAD "<model name=\"r\"><link name=\"a\"><inertial><mass>-1</mass></inertial></link>" DRIVE
          "</model>\n" GOAL TAIL, 3, "<mass> must be positive"},
    {HEAD "<model name=\"r\"><link name=\"a\"><inertial><mass>1</mass><inertia><ixx>1</ixx>"
          "<iyy>1</iyy><izz>1</izz><ixy>2</ixy></inertia></inertial></link>" DRIVE "</model>\n"
          GOAL TAIL, 3, "positive definite"},
    {HEAD "<model name=\"r\"><link name=\"a\"><collision name=\"c\"><geometry><plane/></geometry>"
          "</collision></link>" DRIVE "</model>\n" GOAL TAIL, 3, "cannot have <plane>"},
    {HEAD "<model name=\"r\"><link name=\"a\"><collision name=\"c\"><geometry>" BOX "</geometry>"
          "<surface><contact><collide_bitmask>-1</collide_bitmask></contact></surface>"
          "</collision></link>" DRIVE "</model>\n" GOAL TAIL, 3, "not an unsigned integer"},
    {HEAD "<model name=\"r\"><link name=\"a\"/><link name=\"a\"/>" DRIVE "</model>\n" GOAL TAIL, 3,
     "two links named 'a'"},
    {HEAD "<model name=\"r\"><link name=\"a\"/><link name=\"b\"/><link name=\"c\"/>" JOINTS DRIVE
          "</model>\n" GOAL TAIL, 3, "no <collision>"},
    {HEAD "<model name=\"r\">" DRIVE "</model>\n" GOAL TAIL, 3, "has no <link>"},
};

static void expectError(const Case *c, int index) {
  mgWorld *w = (mgWorld *)1;
  mgError err = {0};
  int rc = mgWorld_loadString(c->xml, strlen(c->xml), "test.world", &w, &err);
  char prefix[64];
  snprintf(prefix, sizeof prefix, "test.world:%d: ", c->line);
  int ok = rc == -1 && w == NULL && err.status == MG_EXIT_INPUT &&
           strstr(err.msg, c->words) != NULL && strchr(err.msg, '\n') == NULL;
  /* line 0: the error is in an included file, named instead */
  if (c->line > 0) ok = ok && strncmp(err.msg, prefix, strlen(prefix)) == 0;
  else ok = ok && strstr(err.msg, "model.sdf:") != NULL;
  if (!ok) {
    fprintf(stderr, "case %d: rc %d status %d message '%s'\n  wanted '%s...%s'\n", index, rc,
            err.status, err.msg, prefix, c->words);
    exit(1);
  }
}

static void testFiles(const char *data) {
  char path[4200];
  mgWorld *w = (mgWorld *)1;
  mgError err = {0};
  ENSURE(mgWorld_load("/nonexistent-microga-dir/x.world", &w, &err) == -1);
  ENSURE(w == NULL && err.status == MG_EXIT_INPUT);
  ENSURE(strstr(err.msg, "/nonexistent-microga-dir/x.world: ") == err.msg);
  memset(&err, 0, sizeof err);
  ENSURE(mgWorld_load(data, &w, &err) == -1 && err.status == MG_EXIT_INPUT);
  ENSURE(strstr(err.msg, "is a directory") != NULL);
  /* an error in an included model names that file and its line */
  const char *xml = HEAD "<include><uri>model://badcrate</uri></include>\n" ROBOT GOAL TAIL;
  memset(&err, 0, sizeof err);
  ENSURE(mgWorld_loadString(xml, strlen(xml), "test.world", &w, &err) == -1);
  snprintf(path, sizeof path, "%s/models/badcrate/model.sdf:7: unsupported geometry <mesh>", data);
  ENSURE(strncmp(err.msg, path, strlen(path)) == 0);
  /* a model.config whose <sdf> leaves the model's directory */
  xml = HEAD "<include><uri>model://escape</uri></include>\n" ROBOT GOAL TAIL;
  memset(&err, 0, sizeof err);
  ENSURE(mgWorld_loadString(xml, strlen(xml), "test.world", &w, &err) == -1);
  snprintf(path, sizeof path,
           "%s/models/escape/model.config:4: <sdf> must name a file inside the model directory", data);
  if (strcmp(err.msg, path) != 0) fprintf(stderr, "escape: got '%s'\n", err.msg);
  ENSURE(strcmp(err.msg, path) == 0 && err.status == MG_EXIT_INPUT);
  /* an empty buffer */
  memset(&err, 0, sizeof err);
  ENSURE(mgWorld_loadString("", 0, "test.world", &w, &err) == -1);
  ENSURE(strcmp(err.msg, "test.world:1: file is empty") == 0 && err.status == MG_EXIT_INPUT);
  /* nesting beyond libxml2's limit */
  size_t depth = 300, len = 0;
  char *deep = malloc(depth * 7 + 64);
  ENSURE(deep);
  len += (size_t)sprintf(deep, "<sdf version=\"1.6\">");
  for (size_t i = 0; i < depth; i++) len += (size_t)sprintf(deep + len, "<a>");
  for (size_t i = 0; i < depth; i++) len += (size_t)sprintf(deep + len, "</a>");
  len += (size_t)sprintf(deep + len, "</sdf>\n");
  memset(&err, 0, sizeof err);
  ENSURE(mgWorld_loadString(deep, len, "test.world", &w, &err) == -1);
  ENSURE(strstr(err.msg, "test.world:1: ") == err.msg && strstr(err.msg, "nest too deeply"));
  free(deep);
}

int main(void) {
  const char *data = MICROGA_TEST_DATA;
  char models[4096];
  snprintf(models, sizeof models, "%s/models", data);
  setenv("MICROGA_MODEL_PATH", models, 1);
  unsetenv("GAZEBO_MODEL_PATH");
  int n = (int)(sizeof cases / sizeof cases[0]);
  for (int i = 0; i < n; i++) expectError(&cases[i], i);
  testFiles(data);
  printf("test_world_errors: %d bad worlds rejected\n", n);
  return 0;
}
