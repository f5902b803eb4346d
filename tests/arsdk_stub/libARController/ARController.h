/* Test stand-in for Parrot ARSDK3's libARController header: declares only
 * the device controller calls and the two Jumping Sumo piloting commands
 * that microga's `export --format arsdk` programs use (see
 * libARDiscovery/ARDiscovery.h beside it). */
#ifndef MICROGA_TEST_ARCONTROLLER_H
#define MICROGA_TEST_ARCONTROLLER_H

#include <stdint.h>

#include <libARDiscovery/ARDiscovery.h>

typedef enum {
  ARCONTROLLER_OK = 0,
  ARCONTROLLER_ERROR = -1
} eARCONTROLLER_ERROR;

typedef enum {
  ARCONTROLLER_DEVICE_STATE_STOPPED = 0,
  ARCONTROLLER_DEVICE_STATE_STARTING,
  ARCONTROLLER_DEVICE_STATE_RUNNING,
  ARCONTROLLER_DEVICE_STATE_PAUSED,
  ARCONTROLLER_DEVICE_STATE_STOPPING,
  ARCONTROLLER_DEVICE_STATE_MAX
} eARCONTROLLER_DEVICE_STATE;

typedef struct ARCONTROLLER_FEATURE_JumpingSumo_t ARCONTROLLER_FEATURE_JumpingSumo_t;
struct ARCONTROLLER_FEATURE_JumpingSumo_t {
  /* flag 1 = use speed and turn; speed and turn in percent, -100..100 */
  eARCONTROLLER_ERROR (*setPilotingPCMD)(ARCONTROLLER_FEATURE_JumpingSumo_t *feature,
                                         uint8_t flag, int8_t speed, int8_t turn);
  /* turns by offset radians from the current heading (+ = counter-clockwise) */
  eARCONTROLLER_ERROR (*sendPilotingAddCapOffset)(ARCONTROLLER_FEATURE_JumpingSumo_t *feature,
                                                  float offset);
};

typedef struct ARCONTROLLER_Device_t {
  ARCONTROLLER_FEATURE_JumpingSumo_t *jumpingSumo;
} ARCONTROLLER_Device_t;

typedef void (*ARCONTROLLER_Device_StateChangedCallback_t)(eARCONTROLLER_DEVICE_STATE newState,
                                                           eARCONTROLLER_ERROR error,
                                                           void *customData);

ARCONTROLLER_Device_t *ARCONTROLLER_Device_New(ARDISCOVERY_Device_t *discoveryDevice,
                                               eARCONTROLLER_ERROR *error);
eARCONTROLLER_ERROR ARCONTROLLER_Device_AddStateChangedCallback(
    ARCONTROLLER_Device_t *deviceController,
    ARCONTROLLER_Device_StateChangedCallback_t stateChangedCallback, void *customData);
eARCONTROLLER_ERROR ARCONTROLLER_Device_Start(ARCONTROLLER_Device_t *deviceController);
eARCONTROLLER_ERROR ARCONTROLLER_Device_Stop(ARCONTROLLER_Device_t *deviceController);
eARCONTROLLER_DEVICE_STATE ARCONTROLLER_Device_GetState(ARCONTROLLER_Device_t *deviceController,
                                                        eARCONTROLLER_ERROR *error);
void ARCONTROLLER_Device_Delete(ARCONTROLLER_Device_t **deviceController);

#endif
