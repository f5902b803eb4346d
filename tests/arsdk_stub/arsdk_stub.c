/* Test stand-in for the ARSDK3 libraries: implements the calls declared in
 * the two stand-in headers beside it by printing them, one a line, to stdout, so
 * tests/export_arsdk.sh can link a generated program against it, run it
 * and check what it would have told the robot. nanosleep is replaced too:
 * a wait is printed ("sleep <s>") and returns at once. With
 * STUB_INTERRUPT_AT=N in the environment, the Nth drive command (pcmd with
 * flag 1) raises SIGINT, as a Ctrl-C in the middle of the plan would. */
#define _POSIX_C_SOURCE 200809L
#include <signal.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <time.h>

#include <libARController/ARController.h>
#include <libARDiscovery/ARDiscovery.h>

struct ARDISCOVERY_Device_t {
  int wifi;
};

/* polls before the controller reports running, to exercise the wait loop */
#define STUB_STARTING_POLLS 2

/* the controller with the stub's own state after the public part */
typedef struct {
  ARCONTROLLER_Device_t pub; /* first, so a pointer to it is a pointer to this */
  ARCONTROLLER_FEATURE_JumpingSumo_t js;
  int polls;
  int drives;       /* pcmd calls with flag 1 so far */
  int interrupt_at; /* raise SIGINT at this drive command; 0 = never */
} StubController;

int nanosleep(const struct timespec *req, struct timespec *rem) {
  (void)rem;
  printf("sleep %.9f\n", (double)req->tv_sec + (double)req->tv_nsec * 1e-9);
  return 0;
}

ARDISCOVERY_Device_t *ARDISCOVERY_Device_New(eARDISCOVERY_ERROR *error) {
  printf("discovery_new\n");
  *error = ARDISCOVERY_OK;
  return calloc(1, sizeof(ARDISCOVERY_Device_t));
}

eARDISCOVERY_ERROR ARDISCOVERY_Device_InitWifi(ARDISCOVERY_Device_t *device,
                                               eARDISCOVERY_PRODUCT product, const char *name,
                                               const char *address, int port) {
  device->wifi = 1;
  printf("init_wifi %d %s %s %d\n", (int)product, name, address, port);
  return ARDISCOVERY_OK;
}

void ARDISCOVERY_Device_Delete(ARDISCOVERY_Device_t **device) {
  printf("discovery_delete\n");
  free(*device);
  *device = NULL;
}

/* the controller a feature belongs to */
static StubController *owner(ARCONTROLLER_FEATURE_JumpingSumo_t *feature) {
  return (StubController *)(void *)((char *)feature - offsetof(StubController, js));
}

static eARCONTROLLER_ERROR pcmd(ARCONTROLLER_FEATURE_JumpingSumo_t *feature, uint8_t flag,
                                int8_t speed, int8_t turn) {
  StubController *stub = owner(feature);
  printf("pcmd %d %d %d\n", flag, speed, turn);
  if (flag == 1 && ++stub->drives == stub->interrupt_at) {
    printf("raise SIGINT\n");
    raise(SIGINT);
  }
  return ARCONTROLLER_OK;
}

static eARCONTROLLER_ERROR capOffset(ARCONTROLLER_FEATURE_JumpingSumo_t *feature, float offset) {
  (void)feature;
  printf("cap %.9g\n", (double)offset);
  return ARCONTROLLER_OK;
}

ARCONTROLLER_Device_t *ARCONTROLLER_Device_New(ARDISCOVERY_Device_t *discoveryDevice,
                                               eARCONTROLLER_ERROR *error) {
  printf("controller_new %d\n", discoveryDevice->wifi);
  StubController *stub = calloc(1, sizeof *stub);
  const char *at = getenv("STUB_INTERRUPT_AT");
  stub->interrupt_at = at ? atoi(at) : 0;
  ARCONTROLLER_Device_t *d = &stub->pub;
  d->jumpingSumo = &stub->js;
  d->jumpingSumo->setPilotingPCMD = pcmd;
  d->jumpingSumo->sendPilotingAddCapOffset = capOffset;
  *error = ARCONTROLLER_OK;
  return d;
}

eARCONTROLLER_ERROR ARCONTROLLER_Device_AddStateChangedCallback(
    ARCONTROLLER_Device_t *deviceController,
    ARCONTROLLER_Device_StateChangedCallback_t stateChangedCallback, void *customData) {
  (void)deviceController;
  (void)customData;
  printf("add_callback %d\n", stateChangedCallback != NULL);
  return ARCONTROLLER_OK;
}

eARCONTROLLER_ERROR ARCONTROLLER_Device_Start(ARCONTROLLER_Device_t *deviceController) {
  (void)deviceController;
  printf("start\n");
  return ARCONTROLLER_OK;
}

eARCONTROLLER_ERROR ARCONTROLLER_Device_Stop(ARCONTROLLER_Device_t *deviceController) {
  (void)deviceController;
  printf("stop\n");
  return ARCONTROLLER_OK;
}

eARCONTROLLER_DEVICE_STATE ARCONTROLLER_Device_GetState(ARCONTROLLER_Device_t *deviceController,
                                                        eARCONTROLLER_ERROR *error) {
  StubController *stub = (StubController *)deviceController;
  *error = ARCONTROLLER_OK;
  if (stub->polls < STUB_STARTING_POLLS) {
    stub->polls++;
    return ARCONTROLLER_DEVICE_STATE_STARTING;
  }
  if (stub->polls++ == STUB_STARTING_POLLS) printf("running\n");
  return ARCONTROLLER_DEVICE_STATE_RUNNING;
}

void ARCONTROLLER_Device_Delete(ARCONTROLLER_Device_t **deviceController) {
  printf("controller_delete\n");
  free(*deviceController);
  *deviceController = NULL;
}
