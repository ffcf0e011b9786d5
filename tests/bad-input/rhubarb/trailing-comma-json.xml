<PHONEME time="0" rhubarb="trailing-comma.json"/>
