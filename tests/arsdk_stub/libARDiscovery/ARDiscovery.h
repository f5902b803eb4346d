/* Test stand-in for Parrot ARSDK3's libARDiscovery header: declares only
 * what microga's `export --format arsdk` programs use, with the names and
 * shapes of the real API, so the generated C can be compiled (and run
 * against tests/arsdk_stub/arsdk_stub.c) without the SDK installed. */
#ifndef MICROGA_TEST_ARDISCOVERY_H
#define MICROGA_TEST_ARDISCOVERY_H

typedef enum {
  ARDISCOVERY_OK = 0,
  ARDISCOVERY_ERROR = -1
} eARDISCOVERY_ERROR;

typedef enum {
  ARDISCOVERY_PRODUCT_JS = 0x0902 /* Jumping Sumo family, the Tuk-Tuk included */
} eARDISCOVERY_PRODUCT;

typedef struct ARDISCOVERY_Device_t ARDISCOVERY_Device_t;

ARDISCOVERY_Device_t *ARDISCOVERY_Device_New(eARDISCOVERY_ERROR *error);
eARDISCOVERY_ERROR ARDISCOVERY_Device_InitWifi(ARDISCOVERY_Device_t *device,
                                               eARDISCOVERY_PRODUCT product, const char *name,
                                               const char *address, int port);
void ARDISCOVERY_Device_Delete(ARDISCOVERY_Device_t **device);

#endif
